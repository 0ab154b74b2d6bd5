"""The executor's velocity estimate (§3) against the simulator's true states: unbiased.

Trial 2 of real jobs with the estimator pendulum's losses fitted to trial 1
(`robot.estimator.calibrate_losses`), with the plan, balance policy and estimator that trial 1
left it, runs again on the MuJoCo robot under many draws of the camera's noise. The estimated
minus the true theta_dot must average to under BIAS_LIMIT over the swing (the open-loop frames
before the hand-over) and at the hand-over (the frame the balance controller takes over).
"""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import numpy as np
import pytest

from pipeline import io
from pipeline.config import Config, compose
from pipeline.settings.fit import trial_smoothing
from pipeline.steps import layout
from pipeline.steps.execute import execute
from pipeline.steps.loop import run_trials
from stages.execute.world import build_world
from stages.fit.losses import fit_losses
from stages.fit.rows import training_rows

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics

BIAS_LIMIT = 0.05  # rad/s
TRIAL = 2  # the first planned trial: its estimator is fitted to the imitation
DRAWS = 30  # of the camera's noise, per job
LOSSES = "robot.estimator.calibrate_losses=true"


@pytest.fixture(scope="module", params=["one_pump", "two_pump"])
def learned(request, tmp_path_factory) -> tuple[Config, Path]:
    """The default learner with the losses fitted, seed 0, its first two trials."""
    config = compose(["seed=0", "tracking=off", f"demo={request.param}", "trials.max=2", LOSSES])
    folder = tmp_path_factory.mktemp(request.param)
    run_trials(config, folder)
    return config, folder


def theta_dot_errors(config: Config, job: Path, replay: Path) -> tuple[np.ndarray, np.ndarray]:
    """Estimated minus true theta_dot of the job's trial 2 run again (`pipeline.steps.execute`,
    in `replay`) under DRAWS noise draws: every swing frame's, and each hand-over's."""
    shutil.copytree(job / layout.trial(TRIAL), replay / layout.trial(TRIAL))
    swing, hand_over = [], []
    for draw in range(DRAWS):
        execute(dataclasses.replace(config, seed=1000 + draw), replay, TRIAL)
        record = io.load_record(replay / layout.record(TRIAL))
        assert record.switch_frame >= 0, "a trial the balance controller never took over"
        error = record.estimated[:, 1] - record.true_states[:, 1]
        swing.append(error[: record.switch_frame])
        hand_over.append(error[record.switch_frame])
    return np.concatenate(swing), np.array(hand_over)


def test_the_velocity_estimate_is_unbiased_over_the_swing_and_at_the_hand_over(learned,
                                                                                tmp_path):
    """|mean(estimated - true theta_dot)| < BIAS_LIMIT on the swing and at the hand-over.

    The paper's idealised pendulum in the filter fails it several times over: it decelerates
    the pendulum too little, in the filter and over the delay (docs/models.md, "The
    estimator's bias").
    """
    swing, hand_over = theta_dot_errors(*learned, tmp_path)
    assert abs(swing.mean()) < BIAS_LIMIT, f"swing: {swing.mean():+.3f} rad/s"
    assert abs(hand_over.mean()) < BIAS_LIMIT, f"hand-over: {hand_over.mean():+.3f} rad/s"


@pytest.mark.parametrize("smoother", ["spline", "white_jerk"])
def test_the_losses_fitted_to_the_imitation_are_the_robots(config, job, smoother):
    """Damping and dry friction fitted to trial 1 (`stages.fit.fit_losses`, as the fit step
    does) within 15 % and 25 % of the hinge's own, b / I and f / I of the simulator."""
    record = io.load_record(job[0] / layout.record(1))
    smoothing = dataclasses.replace(trial_smoothing(config), smoother=smoother,
                                    lam=1e-6)
    rows = training_rows(record, 1, smoothing, float(record.t[-1]), "encoders")
    losses = fit_losses(rows, config.model.angle_at, config.robot.estimator.losses_window_frames)
    world = build_world(config.robot)
    inertia = world.mass_matrix()[1, 1]  # about the hinge (the pendulum's row)
    pendulum = config.robot.pendulum
    assert losses.damping_per_s == pytest.approx(pendulum.damping_nms / inertia, rel=0.15)
    assert losses.friction_rad_s2 == pytest.approx(pendulum.frictionloss_nm / inertia, rel=0.25)
