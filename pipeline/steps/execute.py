"""Step `execute`: trial k's plan run on the MuJoCo robot."""

from __future__ import annotations

from pathlib import Path

from pipeline import io
from pipeline.config import Config
from pipeline.seeds import TRIAL_SEED, rng_for
from pipeline.settings.execute import execution as execution_settings
from pipeline.settings.robot import robot as robot_settings
from pipeline.steps import layout
from stages.execute.trial import execute as run_trial


def execute(config: Config, job: Path, k: int) -> None:
    """Trial k's record.npz, the robot's estimator calibrated as trial k's fit says."""
    job, model = Path(job), Path(job) / layout.model(k)
    robot = robot_settings(config, io.load_estimator_length(model),
                           io.load_estimator_losses(model))
    record = run_trial(robot, io.load_plan(job / layout.plan(k)).accel, io.load_balance(model),
                       execution_settings(config), rng_for(config, TRIAL_SEED, k))
    io.save_record(job / layout.record(k), record)
