"""Stage `execute` (§3, §5): the MuJoCo robot, its servo, its workspace, delayed vision."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pipeline import io
from pipeline.seeds import TRIAL_SEED, rng_for
from pipeline.steps import layout
from stages.evaluate.evaluation import balanced_seconds
from stages.execute.settings import ExecutionSettings
from stages.execute.trial import execute
from stages.execute.world import build_world
from stages.vocabulary import FRAME_DT


def reference_position(commanded: np.ndarray) -> np.ndarray:
    """Hand position the commands ask for: constant acceleration over each frame, from rest."""
    x = np.zeros(commanded.size + 1)
    velocity = 0.0
    for k, u in enumerate(commanded):
        x[k + 1] = x[k] + FRAME_DT * velocity + 0.5 * FRAME_DT**2 * u
        velocity += FRAME_DT * u
    return x


def settings_for(config) -> ExecutionSettings:
    """The settings `pipeline.steps.execute` uses."""
    return ExecutionSettings(capture_angle=config.capture.angle_rad,
                             capture_velocity=config.capture.velocity_rad_s,
                             balance_s=config.success.hold_s + 1.5)


def with_prediction(robot, on: bool):
    """The robot config with Kalman forward prediction over the vision delay on or off."""
    return dataclasses.replace(robot, vision=dataclasses.replace(robot.vision,
                                                                 predict_forward=on))


def test_pendulum_effective_length_is_the_papers(config):
    world = build_world(config.robot)
    assert world.pendulum_effective_length() == pytest.approx(0.29, rel=0.01)
    assert world.substeps == config.robot.physics_hz // 60


@pytest.fixture(scope="module")
def imitation_record(config, demo):
    """The demonstrated hand motion executed open loop, no balance controller."""
    return execute(config.robot, demo.swing_accel, None, settings_for(config),
                   np.random.default_rng(0))


def test_servo_tracks_a_smooth_hand_motion_imperfectly(imitation_record, demo):
    # Not perfect against its own reference (about 2 mm), and the imitated hand path differs
    # from the demonstrated one by about a centimetre (the paper's Figure 5, dotted vs dashed).
    record = imitation_record
    n = record.open_loop_frames
    error = record.true_states[: n + 1, 2] - reference_position(record.commanded)[: n + 1]
    assert 0.001 <= float(np.sqrt(np.mean(error**2))) <= 0.05
    versus_demo = record.true_states[: n + 1, 2] - demo.states[: n + 1, 2]
    assert 0.005 <= float(np.sqrt(np.mean(versus_demo**2))) <= 0.05


def test_open_loop_trial_records_the_commands(config, demo, imitation_record):
    record = imitation_record
    n = demo.transition
    assert record.open_loop_frames == n and record.switch_frame == -1
    np.testing.assert_array_equal(record.commanded[:n], demo.swing_accel)
    assert not record.mode.any()
    # The hand does move as asked, to within a few centimetres.
    error = record.true_states[:, 2] - reference_position(record.commanded)
    assert np.abs(error).max() < 0.05
    assert np.abs(record.true_states[:, 2]).max() > 0.2


def test_hand_stays_in_the_workspace_in_the_trials(config, job):
    folder, summary = job
    for entry in summary["trials"]:
        record = io.load_record(folder / layout.record(entry["trial"]))
        # MuJoCo's joint limit is soft: allow it 5 mm of give, no more.
        assert np.abs(record.true_states[:, 2]).max() <= config.robot.hand.workspace_m + 0.005


@pytest.fixture(scope="module")
def caught(config, job):
    """The first successful trial of the seed-0 job: its number, plan and balance policy."""
    folder, summary = job
    k = summary["trials_to_success"]
    assert summary["success"] and k is not None, summary["trials"]
    plan = io.load_plan(folder / layout.plan(k))
    balance = io.load_balance(folder / layout.model(k))
    return k, plan, balance


@pytest.fixture(scope="module")
def without_prediction(config, caught):
    k, plan, balance = caught
    return execute(with_prediction(config.robot, False), plan.accel, balance,
                   settings_for(config), rng_for(config, TRIAL_SEED, k))


def test_lqr_balances_with_forward_prediction(config, caught):
    k, plan, balance = caught
    record = execute(with_prediction(config.robot, True), plan.accel, balance,
                     settings_for(config), rng_for(config, TRIAL_SEED, k))
    assert record.switch_frame >= 0
    assert balanced_seconds(record, config.success.angle_rad) >= config.success.hold_s
    assert not record.at_limit.any()


def test_lqr_fails_without_forward_prediction(config, without_prediction):
    # §3: the 0.12 s vision delay must be predicted over; the same plan and noise, caught by
    # the balance controller but acting on the delayed estimate, is not balanced.
    record = without_prediction
    assert record.switch_frame >= 0
    assert balanced_seconds(record, config.success.angle_rad) < config.success.hold_s


def test_hand_stays_in_the_workspace_when_the_controller_pushes_out(config,
                                                                    without_prediction):
    record = without_prediction
    assert record.at_limit.any()  # the lost pendulum makes LQR run the hand to a limit
    # MuJoCo's joint limit is soft: allow it 5 mm of give, no more.
    assert np.abs(record.true_states[:, 2]).max() <= config.robot.hand.workspace_m + 0.005


def test_the_filter_predicts_over_the_delay_with_the_hands_measured_motion(config):
    # A hard, fast hand motion, which the servo follows with lag: predicting over the vision
    # delay with the hand's own (encoder) accelerations estimates the pendulum's velocity
    # better than predicting with the commands.
    t = np.arange(60) * FRAME_DT
    accel = 25.0 * np.sin(2 * np.pi * 3.0 * t)
    errors = {}
    for source in ("encoders", "commands"):
        robot = dataclasses.replace(config.robot, estimator=dataclasses.replace(
            config.robot.estimator, hand_from=source))
        record = execute(robot, accel, None, settings_for(config), rng_for(config, TRIAL_SEED, 1))
        errors[source] = np.sqrt(np.mean(
            (record.estimated[10:60, 1] - record.true_states[10:60, 1]) ** 2))
    assert errors["encoders"] < 0.85 * errors["commands"]  # the servo's lag, seen at once


@pytest.mark.parametrize("delay_steps", [0, 1, 9, 10, 70, 72, 96])
def test_vision_sees_the_physics_step_its_delay_names(delay_steps):
    """Frame k's image is of physics step 10 k - delay (the robot at rest before the trial)."""
    from stages.execute.vision import vision_timing

    substeps = 10
    frames_back, seen_after = vision_timing(delay_steps, substeps)
    assert 1 <= seen_after <= substeps
    for k in range(20):
        wanted = substeps * k - delay_steps
        if k >= frames_back:
            assert substeps * (k - frames_back) + seen_after == wanted
        else:
            assert wanted <= 0  # before the first physics step: the start
