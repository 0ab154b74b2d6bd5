"""Safety envelope: whatever the model predicts, the hand stays within its limits.

Deliberately wrong task models make the planner ask for large motions; the plan and the trial
the executor runs must keep every commanded acceleration within robot.hand.accel_limit_m_s2 and
the hand inside robot.hand.workspace_m. MuJoCo's joint limit is soft, so the true hand may press
into it by its give, which the executor's braking keeps to a few millimetres.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_execute import reference_position, settings_for

from pipeline.seeds import TRIAL_SEED, rng_for
from pipeline.settings.fit import balance_design
from pipeline.settings.plan import planner as planner_settings
from pipeline.steps.ingest import ingest_balance
from stages.execute.envelope import braking_envelope
from stages.execute.trial import execute
from stages.fit.balance import fit_balance
from stages.plan.swing_up import plan_swing_up
from stages.plan.target import adjusted_target
from stages.vocabulary import FRAME_DT, BalancePolicy, TaskModel

START = np.array([-np.pi, 0.0, 0.0, 0.0])
# The true hand lags the braking reference by the servo's tracking error: up to 2.2 mm past the
# limit over 20 noise draws of the destabilising case below (1.7-1.8 mm the median).
SOFT_LIMIT_GIVE_M = 0.003
# The learned model is about alpha1 = 0.006, alpha2 = 0.55 (tests/test_plan.py).
WRONG_MODELS = {
    "alpha2_wrong_sign": (0.006, -0.55),
    "alpha2_10x_too_small": (0.006, 0.055),
    "alpha2_50x_too_small": (0.006, 0.01),
    "alpha2_10x_too_large": (0.006, 5.5),
    "alpha1_negative": (-0.3, 0.55),
}


@pytest.fixture(scope="module")
def balance(config, demo_files) -> BalancePolicy:
    """The balance policy fitted on the synthetic balancing data, as trial 1 fits it."""
    return fit_balance(ingest_balance(config, demo_files[1]), balance_design(config))


def _trial(config, demo, model: TaskModel, balance: BalancePolicy):
    """Plan on `model` and execute the plan on the robot: (plan, record)."""
    plan = plan_swing_up(model, adjusted_target(demo, 0.0, 0.0), START, planner_settings(config))
    record = execute(config.robot, plan.accel, balance, settings_for(config),
                     rng_for(config, TRIAL_SEED, 2))
    return plan, record


def _assert_within_envelope(config, plan, record) -> None:
    """Plan and trial commanded within the limits; the true hand inside the workspace."""
    hand = config.robot.hand
    assert np.abs(plan.accel).max() <= hand.accel_limit_m_s2
    assert np.abs(plan.states[:, 2]).max() < hand.workspace_m  # the planned hand path
    assert np.abs(record.commanded).max() <= hand.accel_limit_m_s2
    # The hand path the commands ask for: inside the workspace (to float rounding).
    assert np.abs(reference_position(record.commanded)).max() <= hand.workspace_m + 1e-9
    assert np.abs(record.true_states[:, 2]).max() <= hand.workspace_m + SOFT_LIMIT_GIVE_M


@pytest.mark.parametrize("name", WRONG_MODELS)
def test_a_wrong_model_never_drives_the_hand_beyond_its_limits(config, demo, balance, name):
    alpha1, alpha2 = WRONG_MODELS[name]
    plan, record = _trial(config, demo, TaskModel("parametric", alpha1, alpha2, 57), balance)
    _assert_within_envelope(config, plan, record)


def test_the_wrong_sign_model_really_asks_for_too_much(config, demo, balance):
    """The spline through its bounded knots overshoots the acceleration limit (so the clip and
    the envelope are exercised, not idle)."""
    from stages.plan.knots import knot_basis

    plan, record = _trial(config, demo, TaskModel("parametric", 0.006, -0.55, 57), balance)
    _, basis = knot_basis(plan.accel.size, config.planner.knot_spacing_frames)
    assert np.abs(basis @ plan.knots).max() > 1.2 * config.robot.hand.accel_limit_m_s2
    assert np.abs(record.commanded).max() == pytest.approx(config.robot.hand.accel_limit_m_s2)


def test_a_destabilising_balance_controller_is_held_by_the_envelope(config, demo, balance):
    """LQR with its gain reversed runs the hand away once it takes over: still inside.

    The swing-up is planned on the right model, so that the pendulum gets to the capture
    region and the reversed controller takes over.
    """
    reversed_gain = BalancePolicy(balance.coefficients, -balance.gain)
    plan, record = _trial(config, demo, TaskModel("parametric", 0.006, 0.55, 57), reversed_gain)
    assert record.switch_frame >= 0 and record.at_limit.sum() > 10
    _assert_within_envelope(config, plan, record)


@settings(max_examples=200, deadline=None, database=None, derandomize=True)
@given(
    position=st.floats(-0.5, 0.5), velocity=st.floats(-3.0, 3.0),
    wanted=st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=120),
)
def test_braking_envelope_keeps_any_command_sequence_inside(position, velocity, wanted):
    """From any state that can still stop, clamped commands never leave ±limit or ±accel."""
    limit, accel = 0.5, 30.0
    stop = position + velocity * abs(velocity) / (2 * accel)
    if abs(stop) > limit:  # not a state the executor can be in: it could not stop in time
        velocity = np.sign(velocity) * np.sqrt(2 * accel * max(limit - abs(position), 0.0))
    p, v = position, velocity
    for u in wanted:
        low, high = braking_envelope(p, v, limit, accel)
        assert -accel <= low <= high <= accel
        u = min(max(u, low), high)
        # Peak of the frame's parabola (velocity may cross zero inside the frame).
        crossing = -v / u if u and 0.0 < -v / u < FRAME_DT else FRAME_DT
        peak = p + v * crossing + 0.5 * u * crossing**2
        p, v = p + v * FRAME_DT + 0.5 * u * FRAME_DT**2, v + u * FRAME_DT
        assert abs(p) <= limit + 1e-9 and abs(peak) <= limit + 1e-9
        assert abs(p + v * abs(v) / (2 * accel)) <= limit + 1e-9  # it can still stop
