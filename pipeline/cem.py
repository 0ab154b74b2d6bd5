"""The model-free baseline: the cross-entropy method on the spline knots, scored by real trials.

No model and no planner: the hand motion is the planner's own parameterisation (a cubic spline
through knots every `planner.knot_spacing_frames` frames over the demonstration's swing-up,
`stages.plan.target_knots`), and every candidate is one real trial on the MuJoCo robot through
the same execute stage, balance policy and evaluation as the learner's trials (§7's
"non-model-based" direct learning, applied to the whole trajectory instead of one task
parameter). The search starts at the demonstration's knots: its first trial is the imitation
in knot form. Each generation draws `population` candidates from a Gaussian over the knots
(the first generation: the mean itself and population - 1 draws), ranks them by the trial's
Eq. 6 cost against the demonstration (the planner's objective, measured on the robot), and
moves the mean to that of the `elites` best and the spread towards theirs. It stops at the
first success (the learner's criterion) or when the budget of trials is spent. What is not the
swing-up's learning is the learner's, with the config's options: each generation's balance
controller and the estimator's pendulum come from the trials so far as the learner's would
(`pipeline.steps.fit.balance_policy`, `estimator_length`, `estimator_losses`: designed for the
servo seen in them with `balance.servo_model`, calibrated on them with
`robot.estimator.calibrate_length` and `calibrate_losses`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.config import Config, plain
from pipeline.seeds import CEM_SEED, TRIAL_SEED, rng_for
from pipeline.settings.evaluate import evaluation as evaluation_settings
from pipeline.settings.execute import execution as execution_settings
from pipeline.settings.fit import trial_smoothing
from pipeline.settings.robot import robot as robot_settings
from pipeline.steps import layout
from pipeline.steps.demonstrate import demonstrate
from pipeline.steps.fit import balance_policy, estimator_length, estimator_losses
from pipeline.steps.ingest import ingest
from stages.evaluate.evaluation import balanced_at_end, evaluate_trial
from stages.execute.trial import execute
from stages.execute.world import build_world
from stages.fit.rows import ROW_COLUMNS, training_rows
from stages.fit.servo import fit_servo
from stages.plan.knots import target_knots
from stages.plan.target import adjusted_target
from stages.robot import DisturbanceSettings
from stages.vocabulary import Plan


@dataclass(frozen=True)
class CemSettings:
    """Budget and sizes of one cross-entropy search (conf/robustness.yaml `cem`, `large`)."""

    trials: int
    population: int
    elites: int
    sigma: float  # initial standard deviation of every knot (m/s^2)
    std_smoothing: float  # weight of the elites' spread in the next spread


def next_distribution(candidates: np.ndarray, costs: np.ndarray, std: np.ndarray,
                      settings: CemSettings) -> tuple[np.ndarray, np.ndarray]:
    """The cross-entropy update: mean of the elites, spread moved towards theirs."""
    elite = candidates[np.argsort(costs, kind="stable")[: settings.elites]]
    spread = elite.std(axis=0)
    return elite.mean(axis=0), settings.std_smoothing * spread + (1 - settings.std_smoothing) * std


def cem_search(config: Config, job: Path, settings: CemSettings,
               disturbance: DisturbanceSettings | None = None) -> dict:
    """Run the search in `job` (demonstration and ingested files); its trials and result.

    Returns `trials_to_success` (None if no trial succeeded) and one entry per real trial:
    trial, generation, success, outcome, max_height, cost. With a `disturbance`, the
    successful trial is run once more with it (the same inputs and noise), and
    `disturbed_balanced_at_end` says whether it was still balanced at its end.
    """
    job = Path(job)
    demonstrate(config, job)  # the learner's own first steps
    ingest(config, job)
    target = adjusted_target(io.load_demonstration(job / layout.DEMONSTRATION), 0.0, 0.0)
    basis, mean = target_knots(target, config.planner.knot_spacing_frames)
    world = build_world(robot_settings(config))
    run, judge = execution_settings(config), evaluation_settings(config)
    records, rows = [], np.empty((0, len(ROW_COLUMNS)))
    smoothing = trial_smoothing(config)
    limit = world.accel_limit  # the robot's (a user's model gives its own)
    rng = rng_for(config, CEM_SEED)
    std = np.full(mean.size, settings.sigma)
    trials: list[dict] = []
    generation = 0
    while len(trials) < settings.trials:
        generation += 1
        # The learner's balance primitive and perception, from the trials so far (as its fit).
        servo = fit_servo(records) if config.balance.servo_model and records else None
        balance = balance_policy(config, job, servo)
        robot = robot_settings(config, estimator_length(config, rows),
                               estimator_losses(config, records))
        draws = rng.normal(mean, std, (settings.population, mean.size))
        if generation == 1:
            draws[0] = mean  # the demonstration's knots: the imitation in knot form
        candidates = np.clip(draws, -limit, limit)  # the planner's box on the knots
        costs = []
        for knots in candidates[: settings.trials - len(trials)]:
            accel = np.clip(basis @ knots, -limit, limit)
            k = len(trials) + 1
            record = execute(robot, accel, balance, run, rng_for(config, TRIAL_SEED, k), world)
            records.append(record)
            rows = np.vstack([rows, training_rows(record, k, smoothing,
                                                  config.model.after_plan_s,
                                                  _row_hand(config))])
            candidate = Plan(kind="cem", accel=accel, states=target.states, target=target,
                             knots=knots, cost=float("nan"), iterations=0,
                             reaches_capture=False)
            evaluation = evaluate_trial(record, candidate, judge)
            trials.append({"trial": k, "generation": generation,
                           "success": evaluation.success, "outcome": evaluation.outcome,
                           "max_height": evaluation.max_height, "cost": evaluation.cost})
            if evaluation.success:
                result: dict = {"trials_to_success": k, "trials": trials}
                if disturbance is not None:
                    pushed = execute(dataclasses.replace(robot, disturbance=disturbance), accel,
                                     balance, run, rng_for(config, TRIAL_SEED, k), world)
                    result["disturbed_balanced_at_end"] = balanced_at_end(
                        pushed, judge.success_angle)
                return result
            costs.append(evaluation.cost)
        if len(costs) == settings.population:
            mean, std = next_distribution(candidates, np.array(costs), std, settings)
    return {"trials_to_success": None, "trials": trials}


def _row_hand(config: Config) -> str:
    """The u of the baseline's rows (they only calibrate the estimator's length: no task
    model, so auto has nothing to choose for and keeps the paper's commands)."""
    return "encoders" if plain(config.model.hand_from) == "encoders" else "commands"
