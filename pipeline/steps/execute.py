"""Step `execute`: trial k's plan run on the MuJoCo robot."""

from __future__ import annotations

from pathlib import Path

from pipeline import io, settings
from pipeline.config import Config
from pipeline.steps.layout import TRIAL_SEED, rng_for, trial_dir
from stages.execute import execute as run_trial


def execute(config: Config, job: Path, k: int) -> None:
    """Trial k's record.npz, the robot's estimator calibrated as trial k's fit says."""
    folder = trial_dir(job, k)
    robot = settings.robot(config, io.load_estimator_length(folder / "model.json"),
                           io.load_estimator_losses(folder / "model.json"))
    record = run_trial(robot, io.load_plan(folder / "plan.npz").accel,
                       io.load_balance(folder / "model.json"), settings.execution(config),
                       rng_for(config, TRIAL_SEED, k))
    io.save_record(folder / "record.npz", record)
