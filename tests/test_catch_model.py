"""The learner's model of its own catch (§5) and the band of arrivals it takes, against the
MuJoCo robot's catch of the same arrivals."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline import io
from pipeline.seeds import TRIAL_SEED, rng_for
from pipeline.settings.evaluate import evaluation as evaluation_settings
from pipeline.settings.execute import execution as execution_settings
from pipeline.settings.plan import catch_model
from pipeline.settings.robot import robot as robot_settings
from pipeline.steps import layout
from pipeline.steps.plan import planning_inputs
from stages.evaluate.evaluation import evaluate_trial
from stages.execute.catch_model import Arrival, caught
from stages.execute.trial import execute
from stages.plan.swing_up import plan_swing_up
from stages.task import START, arrival_energy

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics


@pytest.fixture(scope="module")
def trial_2(job, config):
    """The seed-0 job's inputs of trial 2's plan and its model of its catch."""
    folder, _ = job
    model = folder / layout.model(2)
    inputs = planning_inputs(config, folder, 2)
    return inputs, catch_model(config, io.load_balance(model), io.load_estimator_length(model),
                               io.load_estimator_losses(model))


def at(state: list[float]) -> Arrival:
    """An arrival with a hand that was not accelerating."""
    return Arrival(np.array(state), (0.0, 0.0), 0.0)


def test_an_arrival_near_upright_at_rest_is_caught(trial_2):
    _, catch = trial_2
    assert caught(catch, at([-0.2, 0.0, 0.0, 0.0]))


def test_a_pendulum_arriving_too_fast_for_the_capture_region_is_not(trial_2):
    """With energy to pass upright at over 3 rad/s it never enters the region (§5)."""
    _, catch = trial_2
    fast = at([-0.4, 5.0, 0.0, 0.0])
    assert arrival_energy(fast.state, catch.length) > 1.07
    assert not caught(catch, fast)


def test_a_hand_handed_over_fast_towards_its_limit_is_not(trial_2):
    _, catch = trial_2
    assert caught(catch, at([-0.35, 2.5, 0.0, 0.0]))
    assert not caught(catch, at([-0.35, 2.5, 0.4, 1.5]))


def test_the_demonstrated_transition_lies_above_the_bands_middle(trial_2):
    """Along the demonstration's paces c the catch takes a band around c = 0 whose middle (in
    arrival energy) is a slower pace: the demonstrated transition arrives with more energy."""
    inputs, _ = trial_2
    band = inputs.band
    assert band.parameter == "c" and band.low < band.centre < 0.0 <= band.high
    centre = inputs.target({"delta_theta": 0.0, "c": 0.0, "terminal_velocity": 0.0})
    assert centre.c == band.centre
    middle = 0.5 * (band.energy_low + band.energy_high)
    assert centre.aim_energy == pytest.approx(middle, abs=0.01)  # linear between the family's
    demonstrated = arrival_energy(inputs.demo.states[inputs.demo.transition], inputs.length)
    assert band.energy_low < centre.aim_energy < demonstrated <= band.energy_high


@pytest.mark.slow
def test_what_the_model_says_the_catch_takes_the_robot_catches(trial_2, config):
    """Trial 2's plan made for paces inside the band and beyond it, run on the MuJoCo robot:
    the paces the learner's model of its catch takes succeed, one far beyond them does not."""
    inputs, catch = trial_2
    robot = robot_settings(config, catch.length, catch.losses)
    outcomes = {}
    for c in (inputs.band.centre, inputs.band.centre - 0.1, 0.3):
        target = inputs.target({"delta_theta": 0.0, "c": c - inputs.band.centre,
                                "terminal_velocity": 0.0})
        plan = plan_swing_up(inputs.model, target, START, inputs.settings, inputs.rows,
                             inputs.last_accel)
        record = execute(robot, plan.accel, catch.policy, execution_settings(config),
                         rng_for(config, TRIAL_SEED, 2))
        outcomes[round(c, 3)] = evaluate_trial(record, plan, evaluation_settings(config)).outcome
    centre, slower, fast = outcomes.values()
    assert centre == slower == "success", outcomes
    assert fast != "success", outcomes
