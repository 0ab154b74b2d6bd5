"""Step `fit`: the task model from all trials so far and the balance policy (Eqs. 3-5)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from pipeline import io, settings
from pipeline.config import Config, plain
from pipeline.steps.layout import trial_dir
from stages.fit import fit_parametric, fit_servo, fit_task_model, plannable_servo
from stages.fit.balance import BalanceDesign, fit_balance
from stages.vocabulary import FRAME_DT, GRAVITY, BalanceData, BalancePolicy


def fit(config: Config, job: Path, k: int) -> None:
    """Trial k's model.json: task model, balance policy and the estimator's pendulum length."""
    database = io.read_npz(trial_dir(job, k - 1) / "database.npz")
    rows = database["rows"]
    model = fit_task_model(plain(config.model.kind), rows, plain(config.model.angle_at),
                           config.model.window_frames, settings.local_model(config))
    # The earlier trials' records are read only where the servo model is used
    # (balance.servo_model, model.hand_from).
    through_servo = str(database["hand_from"]) == "encoders"
    records = ([io.load_record(trial_dir(job, j) / "record.npz") for j in range(1, k)]
               if config.balance.servo_model or through_servo else [])
    servo = fit_servo(records) if records else None  # one fit for both of its uses
    if through_servo and servo is not None:
        model = dataclasses.replace(model, servo=plannable_servo(servo))
    io.write_json(trial_dir(job, k) / "model.json", {
        "task_model": model, "balance": balance_policy(config, job, servo),
        "estimator_length_m": estimator_length(config, rows)})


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
    designed = settings.robot_pendulum_length(config)
    if len(rows) == 0 or not config.robot.estimator.calibrate_length:
        return designed
    alpha2 = fit_parametric(rows, plain(config.model.angle_at), config.model.window_frames).alpha2
    length = FRAME_DT * GRAVITY / alpha2 if alpha2 > 0 else designed
    contradicted = abs(length / designed - 1.0) > config.robot.estimator.calibrate_tolerance
    return length if contradicted and 0.5 * designed < length < 2 * designed else designed


def balance_design(config: Config) -> BalanceDesign:
    """The balance controller's design (`balance`): the catch's Eq. 4 weights, the hold's from
    `balance.hold.after_s` after the take-over (none: the catch's throughout), Eq. 3's form."""
    b = config.balance
    hold = b.hold
    return BalanceDesign(q=list(b.q), r=b.r, hand_state_terms=b.hand_state_terms,
                         hold_q=None if hold is None else list(hold.q),
                         hold_after_frames=0 if hold is None else round(hold.after_s / FRAME_DT))


def balance_policy(config: Config, job: Path, servo: np.ndarray | None = None) -> BalancePolicy:
    """The balance policy (Eqs. 3-5) fitted to the job's ingested balancing data; with
    `balance.servo_model`, for `servo`, the servo seen in the trial records so far
    (`stages.fit.fit_servo`; None before the first trial)."""
    b = io.read_npz(Path(job) / "ingest" / "balancing.npz")
    return fit_balance(BalanceData(str(b["source"]), b["states"], b["accel"]),
                       balance_design(config), servo if config.balance.servo_model else None)
