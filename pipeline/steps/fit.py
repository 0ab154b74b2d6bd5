"""Step `fit`: the task model from all trials so far and the balance policy (Eqs. 3-5)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.config import Config, plain
from pipeline.settings.fit import balance_design, trial_smoothing
from pipeline.settings.fit import local_model as local_model_settings
from pipeline.settings.robot import robot_pendulum_length
from pipeline.steps import layout
from stages.fit.balance import fit_balance
from stages.fit.losses import fit_losses
from stages.fit.parametric import fit_parametric
from stages.fit.rows import training_rows
from stages.fit.servo import fit_servo, plannable_servo
from stages.fit.task_model import fit_task_model
from stages.vocabulary import (
    FRAME_DT,
    GRAVITY,
    BalanceData,
    BalancePolicy,
    PendulumLosses,
    TrialRecord,
)


def fit(config: Config, job: Path, k: int) -> None:
    """Trial k's model.json: task model, balance policy and the estimator's pendulum (its
    length and losses)."""
    job = Path(job)
    database = io.read_npz(job / layout.database(k - 1))
    rows = database["rows"]
    model = fit_task_model(plain(config.model.kind), rows, plain(config.model.angle_at),
                           config.model.window_frames, local_model_settings(config))
    # The earlier trials' records are read only where the servo model is used
    # (balance.servo_model, model.hand_from) or the estimator's losses are fitted to them.
    through_servo = str(database["hand_from"]) == "encoders"
    with_servo = config.balance.servo_model or through_servo
    records = ([io.load_record(job / layout.record(j)) for j in range(1, k)]
               if with_servo or config.robot.estimator.calibrate_losses else [])
    servo = fit_servo(records) if with_servo and records else None  # one fit, both uses
    if through_servo and servo is not None:
        model = dataclasses.replace(model, servo=plannable_servo(servo))
    io.write_json(job / layout.model(k), {
        "task_model": model, "balance": balance_policy(config, job, servo),
        "estimator_length_m": estimator_length(config, rows),
        "estimator_losses": estimator_losses(config, records)})


def estimator_length(config: Config, rows: np.ndarray) -> float:
    """The estimator's idealised pendulum length (§3): the designer's `robot.estimator.length_m`
    (or the model's own where that is null), or with `robot.estimator.calibrate_length`,
    calibrated on the robot's trials so far: g dt / a2 of Eq. 1 fitted to them, where that is
    more than `robot.estimator.calibrate_tolerance` (relative) from the designer's and less
    than twice or half of it.

    Eq. 1 is the idealised pendulum (a2 = g dt / l), so the trials measure its length whichever
    task model the planner uses; a designer's length that is off puts the estimated velocity at
    the catch off, and the catch can run the hand into its workspace limit.
    """
    designed = robot_pendulum_length(config)
    if len(rows) == 0 or not config.robot.estimator.calibrate_length:
        return designed
    alpha2 = fit_parametric(rows, plain(config.model.angle_at), config.model.window_frames).alpha2
    length = FRAME_DT * GRAVITY / alpha2 if alpha2 > 0 else designed
    contradicted = abs(length / designed - 1.0) > config.robot.estimator.calibrate_tolerance
    return length if contradicted and 0.5 * designed < length < 2 * designed else designed


def estimator_losses(config: Config, records: list[TrialRecord]) -> PendulumLosses:
    """The estimator pendulum's losses (§3, beyond the paper): the designer's
    (`robot.estimator.damping_per_s`, `friction_rad_s2`), or with
    `robot.estimator.calibrate_losses` fitted to the trials so far (`stages.fit.fit_losses`):
    each whole trial up to any hand-over, the free swing after the plan included, its u the
    hand signal that drives the filter (`robot.estimator.hand_from`).
    """
    e = config.robot.estimator
    if not records or not e.calibrate_losses:
        return PendulumLosses(e.damping_per_s, e.friction_rad_s2)
    smoothing = trial_smoothing(config)
    rows = np.vstack([training_rows(record, j, smoothing, float(record.t[-1]), plain(e.hand_from))
                      for j, record in enumerate(records, 1)])
    return fit_losses(rows, plain(config.model.angle_at), e.losses_window_frames)


def balance_policy(config: Config, job: Path, servo: np.ndarray | None = None) -> BalancePolicy:
    """The balance policy (Eqs. 3-5) fitted to the job's ingested balancing data; with
    `balance.servo_model`, for `servo`, the servo seen in the trial records so far
    (`stages.fit.fit_servo`; None before the first trial)."""
    b = io.read_npz(Path(job) / layout.BALANCING)
    return fit_balance(BalanceData(str(b["source"]), b["states"], b["accel"]),
                       balance_design(config), servo if config.balance.servo_model else None)
