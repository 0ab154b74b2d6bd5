"""adjust=auto (§7): the task parameter whose effect on the plan explains the deviation."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.config import compose
from pipeline.settings.evaluate import adjust as adjust_settings
from pipeline.settings.plan import planner as planner_settings
from pipeline.settings.task import reward as reward_weights
from stages.evaluate.choice import choose_parameter, explained, on_phase
from stages.plan.swing_up import plan_swing_up
from stages.plan.target import adjusted_target
from stages.task import START
from stages.vocabulary import TASK_PARAMETERS, TaskModel, TrialRecord

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics

MODEL = TaskModel(kind="parametric", alpha1=0.006, alpha2=0.55, n_frames=57)
AUTO = adjust_settings(compose(["adjust=auto"]))  # the shipped candidates and their searches


def test_only_the_parameter_that_moves_the_deviation_explains_it():
    """Constructed effects: one moves the transition angle, one the early hand motion."""
    weights = np.ones((11, 4))
    angle_at_end, early_hand = np.zeros((11, 4)), np.zeros((11, 4))
    angle_at_end[-1, 0] = 0.2
    early_hand[1:4, 2] = 0.05
    effects = {"delta_theta": angle_at_end, "c": early_hand}
    scores = explained(3 * angle_at_end, effects, weights)
    assert scores == {"delta_theta": pytest.approx(1.0), "c": 0.0}
    assert explained(-angle_at_end, effects, weights)["delta_theta"] == pytest.approx(-1.0)
    mixed = explained(angle_at_end + 0.5 * early_hand, effects, weights)
    assert 0 < mixed["c"] < mixed["delta_theta"] < 1
    # A candidate the plan does not respond to explains nothing.
    assert explained(angle_at_end, {"c": np.zeros((11, 4))}, weights) == {"c": 0.0}


def a_record(states: np.ndarray, hand_accel: np.ndarray) -> TrialRecord:
    """A trial whose pendulum and hand followed `states`, the hand accelerating by
    `hand_accel` as commanded (the rest of the record is inert)."""
    n = states.shape[0] - 1
    t = np.arange(n + 1) / 60.0
    return TrialRecord(t=t, true_states=states, measured_t=t, measured=states[:, [0, 2]],
                       estimated=states.copy(), commanded=hand_accel, hand_accel=hand_accel,
                       mode=np.zeros(n, dtype=np.int8), at_limit=np.zeros(n + 1, dtype=bool),
                       switch_frame=-1, open_loop_frames=n)


@pytest.mark.parametrize("parameter", TASK_PARAMETERS)
@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_the_parameter_behind_a_deviation_is_chosen(config, demo, parameter, direction):
    """An execution that missed the plan by exactly what moving one parameter would change,
    the hand doing what was planned (no following error: the model was wrong)."""
    settings = planner_settings(config)

    def replan(parameters):
        return plan_swing_up(MODEL, adjusted_target(demo, **parameters), START, settings)

    base = replan({})
    n = base.states.shape[0] - 1
    moved = replan({parameter: direction * AUTO.candidates[parameter].initial})
    executed = base.states - (on_phase(moved.states, n + 1) - base.states)
    choice = choose_parameter(replan, base, a_record(executed, base.accel), MODEL, None, AUTO,
                              reward_weights(config), direction)
    assert choice.parameter == parameter
    assert choice.scores[parameter] == pytest.approx(1.0)
    assert max(s for name, s in choice.scores.items() if name != parameter) < 0.9
    assert set(choice.details) == set(TASK_PARAMETERS)
    assert choice.details[parameter]["following_error"] == pytest.approx(0.0, abs=1e-9)
