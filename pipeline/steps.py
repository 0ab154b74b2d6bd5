"""The stages as steps on a job directory: read inputs, call the stage, write outputs.

One code path serves the in-process trial loop (`pipeline.run`) and the DVC stage entry points
(`pipeline.dvc_stages`), so both give identical numbers. Layout of a job directory:

    demo/demonstration.csv, demo/balancing.csv   the recorded demonstrations (synthetic ones)
    ingest/demonstration.npz, ingest/balancing.npz
    trials/0/learner.json, trials/0/database.npz  the state before trial 1
    trials/K/model.json, plan.npz, record.npz, evaluation.json, learner.json, database.npz
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from pipeline import io
from pipeline.config import PROJECT_ROOT, Config, code_digest
from pipeline.pause import pause_point
from stages.vocabulary import (
    FRAME_DT,
    BalanceData,
    BalancePolicy,
    Demonstration,
    LearnerState,
    Plan,
    TaskModel,
    task_parameters,
)

if TYPE_CHECKING:
    from stages.plan import PlannerSettings

DEMO_SEED, TRIAL_SEED = 1, 2  # streams of the seed: demonstrator noise, trial vision noise
START = np.array([-np.pi, 0.0, 0.0, 0.0])  # every swing-up starts hanging, the hand centred


def rng_for(config: Config, stream: int, index: int = 0) -> np.random.Generator:
    """A random generator determined by the config's seed, a stream and an index."""
    return np.random.default_rng([config.seed, stream, index])


def trial_dir(job: Path, k: int) -> Path:
    """Folder of trial k (0 holds the state before trial 1)."""
    return Path(job) / "trials" / str(k)


def user_path(path: str) -> Path:
    """A user path, relative to the project root when not absolute."""
    p = Path(path)
    return p if p.is_absolute() else PROJECT_ROOT / p


def check_user_files(config: Config) -> None:
    """Check the user's files the config names, before any job starts: the format of the
    recordings, and that a robot MJCF compiles and has the joints and actuator it needs."""
    from stages.ingest import read_recording

    for source in (config.demo.path, config.demo.balance_path):
        if source:
            read_recording(user_path(source))
    if config.robot.path:
        from stages.execute.world import build_world

        build_world(config.robot)


def _write_recording(path: Path, recording) -> None:
    """The documented CSV format: header t,theta,x; s, rad, m."""
    rows = np.column_stack([recording.t, recording.theta, recording.x])
    lines = ["t,theta,x"] + [f"{t:.6f},{th:.6f},{x:.6f}" for t, th, x in rows]
    io.write_text(path, "\n".join(lines) + "\n")


def _copy_user_file(config: Config, source: str, target: Path,
                    check: Callable[[Config, Path], object]) -> None:
    """Check a user's recording with ingestion's own checks, then copy it into the job.

    Checked where the user put it, so every error names the user's file, not the job's copy.
    """
    path = user_path(source)
    check(config, path)
    io.write_bytes(target, path.read_bytes())


def demonstrate(config: Config, job: Path) -> tuple[Path, Path]:
    """The demonstration files in `job/demo/`: the user's, or the synthetic demonstrator's.

    The first step of a job, so it checks all the user's files before anything is written.
    """
    from stages.ingest.demonstrator import demonstrate_balancing, demonstrate_swing_up

    check_user_files(config)
    d, human = config.demo, config.demo.demonstrator
    swing_path = Path(job) / "demo" / "demonstration.csv"
    balance_path = Path(job) / "demo" / "balancing.csv"
    if d.path:
        _copy_user_file(config, d.path, swing_path, ingest_swing_up)
    if d.balance_path:
        _copy_user_file(config, d.balance_path, balance_path, ingest_balance)
    if not d.path:
        capture = (config.capture.angle_rad, config.capture.velocity_rad_s)
        rec = demonstrate_swing_up(human.pumps, human.length_m, human.hand_range_m, capture,
                                   human.balance_after_s, human.angle_noise_rad,
                                   human.position_noise_m, rng_for(config, DEMO_SEED, 0),
                                   human.pump_accel_m_s2)
        _write_recording(swing_path, rec)
    if not d.balance_path:
        # Balancing data are recorded with the robot's pendulum (§5).
        length = (robot_pendulum_length(config) if human.balance_length_m is None
                  else human.balance_length_m)
        rec = demonstrate_balancing(length, human.balance_data_s,
                                    human.balance_push_rad_s, human.balance_hand_noise_m_s2,
                                    human.angle_noise_rad, human.position_noise_m,
                                    rng_for(config, DEMO_SEED, 1))
        _write_recording(balance_path, rec)
    return swing_path, balance_path


def robot_pendulum_length(config: Config) -> float:
    """The robot's pendulum length (its Kalman filter's, or its model's; see
    `stages.execute.world.pendulum_length`)."""
    from stages.execute.world import pendulum_length

    return pendulum_length(config.robot)


def demo_length_ratio(config: Config) -> float:
    """How many times the demonstration's pendulum the one it is rescaled to is (1: none)."""
    d = config.demo
    if not d.rescale:
        return 1.0
    target = robot_pendulum_length(config) if d.rescale_to_m is None else d.rescale_to_m
    return target / d.pendulum_length()


def ingest_swing_up(config: Config, path: Path) -> Demonstration:
    """The demonstration at `path` ingested with the config's capture region and smoothing,
    Froude-rescaled to the robot's pendulum if asked (`demo.rescale`)."""
    from stages.ingest import ingest_demonstration

    return ingest_demonstration(path, config.capture.angle_rad, config.capture.velocity_rad_s,
                                config.smoothing.swing, demo_length_ratio(config))


def ingest_balance(config: Config, path: Path) -> BalanceData:
    """The balancing data at `path` ingested with the config's smoothing."""
    from stages.ingest import ingest_balancing

    return ingest_balancing(path, config.smoothing.balance)


def ingest(config: Config, job: Path, swing_path: Path, balance_path: Path) -> None:
    """Stage `ingest` on files: the demonstration, the balancing data, the initial state."""
    from stages.fit import ROW_COLUMNS

    demo = ingest_swing_up(config, swing_path)
    balancing = ingest_balance(config, balance_path)
    job = Path(job)
    io.save_demonstration(job / "ingest" / "demonstration.npz", demo)
    io.write_npz(job / "ingest" / "balancing.npz", source=balancing.source,
                 states=balancing.states, accel=balancing.accel)
    start = trial_dir(job, 0)
    write_database(start / "database.npz", np.empty((0, len(ROW_COLUMNS))),
                   config.model.hand_from)
    io.write_json(start / "learner.json", LearnerState())


def _previous(job: Path, k: int) -> LearnerState:
    """The learner state after trial k-1."""
    return io.load_learner(trial_dir(job, k - 1) / "learner.json")


def trial_needed(config: Config, job: Path, k: int) -> bool:
    """Trial k runs unless an earlier trial succeeded or k is beyond trials.max."""
    return k <= config.trials.max and not _previous(job, k).succeeded


def _skip(path: Path) -> None:
    """Mark an output of a trial that did not run (DVC needs every declared output)."""
    if path.suffix == ".npz":
        io.write_npz(path, skipped=True)
    else:
        io.write_json(path, {"skipped": True})


def fit(config: Config, job: Path, k: int) -> None:
    """Stage `fit` on files: task model from all trials so far, balance policy (Eq. 3-5)."""
    out = trial_dir(job, k) / "model.json"
    if not trial_needed(config, job, k):
        return _skip(out)
    from stages.fit import fit_servo, fit_task_model, plannable_servo

    database = io.read_npz(trial_dir(job, k - 1) / "database.npz")
    rows = database["rows"]
    model = fit_task_model(config.model.kind, rows, config.model.angle_at,
                           config.model.window_frames, local_model_settings(config))
    # the earlier trials' records only where the servo model is used (balance.servo_model,
    # model.hand_from)
    through_servo = str(database["hand_from"]) == "encoders"
    records = ([io.load_record(trial_dir(job, j) / "record.npz") for j in range(1, k)]
               if config.balance.servo_model or through_servo else [])
    servo = fit_servo(records) if records else None  # one fit for both of its uses
    if through_servo and servo is not None:
        model = dataclasses.replace(model, servo=plannable_servo(servo))
    io.write_json(out, {"task_model": model, "balance": balance_policy(config, job, servo),
                        "estimator_length_m": estimator_length(config, rows)})


def estimator_length(config: Config, rows) -> float:
    """The estimator's idealised pendulum length (§3): the designer's `robot.estimator.length_m`
    (or the model's own where that is null), or with `robot.estimator.calibrate_length`,
    calibrated on the robot's trials so far: g dt / a2 of Eq. 1 fitted to them, where that is
    more than `robot.estimator.calibrate_tolerance` (relative) from the designer's and less
    than twice or half of it.

    Eq. 1 is the idealised pendulum (a2 = g dt / l), so the trials measure its length whichever
    task model the planner uses. Measured on drawn plants: the designer's 0.29 m on a 0.34 m
    pendulum put the estimated velocity at the catch 0.5-1 rad/s low, and the catch ran the
    hand into its workspace limit; Eq. 1 fitted to trial 1 gave 0.334 m.
    """
    from stages.fit import fit_parametric
    from stages.vocabulary import GRAVITY

    designed = robot_pendulum_length(config)
    if len(rows) == 0 or not config.robot.estimator.calibrate_length:
        return designed
    alpha2 = fit_parametric(rows, config.model.angle_at, config.model.window_frames).alpha2
    length = FRAME_DT * GRAVITY / alpha2 if alpha2 > 0 else designed
    contradicted = abs(length / designed - 1.0) > config.robot.estimator.calibrate_tolerance
    return length if contradicted and 0.5 * designed < length < 2 * designed else designed


def balance_policy(config: Config, job: Path, servo: np.ndarray | None = None):
    """The balance policy (Eq. 3-5) fitted to the job's ingested balancing data; with
    `balance.servo_model`, for `servo`, the servo seen in the trial records so far
    (`stages.fit.fit_servo`; None before the first trial)."""
    from stages.fit import fit_balance

    b = io.read_npz(Path(job) / "ingest" / "balancing.npz")
    return fit_balance(BalanceData(str(b["source"]), b["states"], b["accel"]),
                       list(config.balance.q), config.balance.r,
                       servo if config.balance.servo_model else None)


def local_model_settings(config: Config):
    """The nonparametric model's settings from the config."""
    from stages.fit import LocalModelSettings
    from stages.fit.lwr import BandwidthSearch

    m = config.model.lwr
    search = BandwidthSearch(tuple(m.search.multipliers), m.search.folds, m.search.sweeps,
                             m.search.split, m.search.rule)
    fixed = None if m.bandwidths is None else tuple(m.bandwidths)
    return LocalModelSettings(ridge=m.ridge, cutoff=m.cutoff, oversmoothing=m.oversmoothing,
                              search=search, bandwidths=fixed, inputs=tuple(m.inputs),
                              required=tuple(m.required), local_form=m.local_form)


def reward_weights(config: Config):
    """The Eq. 6 weights of the planner config (the plan's objective and the reported cost)."""
    from stages.task import Eq6Weights

    p = config.planner
    return Eq6Weights(state=np.array(p.weights.as_list()), control=p.control_weight,
                      transition=np.array(p.transition_weights.as_list()))


def planner_settings(config: Config, balance: BalancePolicy | None = None):
    """The planner's settings from the config, the hand's limits from the robot's model, and
    with `balance` the hand's motion in its catch (over `planner.catch_horizon_s`)."""
    from stages.execute.world import build_world
    from stages.plan import DataSupport, PlannerSettings

    p = config.planner
    robot = build_world(config.robot)
    catch = ()
    if balance is not None and p.catch_horizon_s > 0:
        from stages.fit import catch_hand_response

        frames = round(p.catch_horizon_s / FRAME_DT)
        catch = tuple(map(tuple, catch_hand_response(balance, frames).tolist()))
    return PlannerSettings(
        knot_spacing_frames=p.knot_spacing_frames, reward=reward_weights(config),
        workspace_m=robot.workspace, workspace_margin_m=p.workspace_margin_m,
        workspace_weight=p.workspace_weight, accel_limit=robot.accel_limit,
        braking_accel=p.braking_fraction * robot.accel_limit,
        max_iterations=p.max_iterations, capture_angle=config.capture.angle_rad,
        capture_velocity=config.capture.velocity_rad_s,
        support=DataSupport(weight=p.support.weight, min_relative=p.support.min_relative),
        step_weight=p.step_weight, catch_response=catch,
    )


def plan(config: Config, job: Path, k: int) -> None:
    """Stage `plan` on files: imitation on trial 1, then the optimised swing-up."""
    out = trial_dir(job, k) / "plan.npz"
    if not trial_needed(config, job, k):
        return _skip(out)
    from stages.plan import adjusted_target, imitation_plan

    inputs = planning_inputs(config, job, k)
    if inputs.model.n_frames == 0:
        result = imitation_plan(adjusted_target(inputs.demo,
                                                **task_parameters(inputs.learner)))
    else:
        result = inputs.replan(task_parameters(inputs.learner))
    io.save_plan(out, result)


@dataclass(frozen=True)
class PlanningInputs:
    """What trial k's plan is made from: the demonstration, the learner state after trial
    k - 1, trial k's model and its training rows, and the hand motion of the last trial."""

    demo: Demonstration
    learner: LearnerState
    model: TaskModel
    rows: np.ndarray
    last_accel: np.ndarray
    settings: PlannerSettings

    def replan(self, parameters: dict[str, float]) -> Plan:
        """Trial k's plan (the model's) for the target these task parameters adjust."""
        from stages.plan import adjusted_target, plan_swing_up

        return plan_swing_up(self.model, adjusted_target(self.demo, **parameters), START,
                             self.settings, self.rows, self.last_accel)


def planning_inputs(config: Config, job: Path, k: int) -> PlanningInputs:
    """The inputs of trial k's plan, read from the job's files."""
    demo = io.load_demonstration(Path(job) / "ingest" / "demonstration.npz")
    learner = _previous(job, k)
    last = demo.swing_accel if learner.last_plan is None else np.array(learner.last_plan)
    model_path = trial_dir(job, k) / "model.json"
    return PlanningInputs(
        demo=demo, learner=learner, model=io.load_model(model_path),
        rows=io.read_npz(trial_dir(job, k - 1) / "database.npz")["rows"], last_accel=last,
        settings=planner_settings(config, io.load_balance(model_path)))


def execute(config: Config, job: Path, k: int) -> None:
    """Stage `execute` on files: run the plan on the MuJoCo robot."""
    out = trial_dir(job, k) / "record.npz"
    if not trial_needed(config, job, k):
        return _skip(out)
    from stages.execute import execute as run_trial

    the_plan = io.load_plan(trial_dir(job, k) / "plan.npz")
    balance = io.load_balance(trial_dir(job, k) / "model.json")
    robot = calibrated_robot(config, io.load_estimator_length(trial_dir(job, k) / "model.json"))
    record = run_trial(robot, the_plan.accel, balance, execution_settings(config),
                       rng_for(config, TRIAL_SEED, k))
    io.save_record(out, record)


def calibrated_robot(config: Config, estimator_length_m: float):
    """The config's robot with the estimator's pendulum length calibrated (`estimator_length`)."""
    robot = config.robot
    return dataclasses.replace(robot, estimator=dataclasses.replace(
        robot.estimator, length_m=estimator_length_m))


def execution_settings(config: Config):
    """How a trial runs (capture region, length of the balancing phase) from the config."""
    from stages.execute import ExecutionSettings

    return ExecutionSettings(
        capture_angle=config.capture.angle_rad, capture_velocity=config.capture.velocity_rad_s,
        balance_s=config.success.hold_s + 1.5,
    )


def evaluation_settings(config: Config):
    """The success criterion and the Eq. 6 weights of the reported cost from the config."""
    from stages.evaluate import EvaluationSettings

    return EvaluationSettings(
        hold_s=config.success.hold_s, success_angle=config.success.angle_rad,
        capture_angle=config.capture.angle_rad, reward=reward_weights(config),
    )


def evaluate(config: Config, job: Path, k: int) -> None:
    """Stage `evaluate` on files: verdict, next learner state, training database."""
    folder = trial_dir(job, k)
    previous = io.read_npz(trial_dir(job, k - 1) / "database.npz")
    previous_db, hand = previous["rows"], str(previous["hand_from"])
    if not trial_needed(config, job, k):
        _skip(folder / "evaluation.json")
        io.write_json(folder / "learner.json", _previous(job, k))
        write_database(folder / "database.npz", previous_db, hand, previous["hand_residuals"])
        return
    from stages.evaluate import ParameterChoice, evaluate_trial, next_learner_state
    from stages.fit import training_rows

    record = io.load_record(folder / "record.npz")
    the_plan = io.load_plan(folder / "plan.npz")
    model = io.load_model(folder / "model.json")
    evaluation = evaluate_trial(record, the_plan, evaluation_settings(config))
    adjust = adjust_settings(config)
    chooser = None
    if adjust.strategy == "auto":
        from stages.evaluate.choice import choose_parameter

        def chooser(direction: float) -> ParameterChoice:
            """auto's choice after trial k: replans of trial k for perturbed task parameters."""
            inputs = planning_inputs(config, job, k)
            return choose_parameter(inputs.replan, the_plan, record, inputs.model, inputs.rows,
                                    adjust, reward_weights(config), direction)

    learner = next_learner_state(_previous(job, k), k, the_plan, model, record, evaluation,
                                 adjust, config.capture.angle_rad, chooser,
                                 io.load_estimator_length(folder / "model.json"))
    io.write_json(folder / "evaluation.json", evaluation)
    io.write_json(folder / "learner.json", learner)
    m = config.model
    residuals = previous["hand_residuals"]
    if hand == "auto":  # decided on the first trial the robot ran
        from stages.fit import hand_source

        hand, measured = hand_source(record, m.trial_smoothing, m.after_plan_s, m.angle_at,
                                     m.window_frames, m.auto_residual_ratio)
        residuals = [measured["commands"], measured["encoders"]]
    rows = training_rows(record, k, m.trial_smoothing, m.after_plan_s, hand)
    write_database(folder / "database.npz", np.vstack([previous_db, rows]), hand, residuals)


def write_database(path: Path, rows: np.ndarray, hand_from: str,
                   hand_residuals: Sequence[float] = (np.nan, np.nan)) -> None:
    """The training database: the rows, what their u is (`model.hand_from`; auto until the
    first trial decides) and the Eq. 1 residuals (commands, encoders) auto decided on."""
    io.write_npz(path, rows=rows, hand_from=hand_from, hand_residuals=np.asarray(hand_residuals,
                                                                               dtype=float))


def adjust_settings(config: Config):
    """The direct task-level learning settings from the config."""
    from stages.evaluate import AdjustSettings, SearchSettings

    a = config.adjust
    return AdjustSettings(
        a.strategy, a.initial, a.step, a.stall.min_height_gain, a.stall.min_parameter_change,
        a.stall.min_plan_change,
        {name: SearchSettings(c.initial, c.step) for name, c in a.candidates.items()})


def trial_summary(config: Config, job: Path, k: int) -> dict | None:
    """The per-trial entry of summary.json, or None if trial k did not run."""
    folder = trial_dir(job, k)
    if not (folder / "evaluation.json").exists():
        return None
    evaluation = io.read_json(folder / "evaluation.json")
    if evaluation.get("skipped"):
        return None
    model = io.read_json(folder / "model.json")["task_model"]
    the_plan = io.load_plan(folder / "plan.npz")
    return {
        "trial": k, "kind": the_plan.kind, "success": evaluation["success"],
        "outcome": evaluation["outcome"], "max_height": evaluation["max_height"],
        "alpha1": model["alpha1"], "alpha2": model["alpha2"],
        **{f"bandwidth_{name}": value for name, value in (model.get("bandwidths") or {}).items()},
        **{f"cv_bandwidth_{name}": value
           for name, value in (model.get("cv_bandwidths") or {}).items()},
        "cv_rmse": model.get("cv_rmse"),
        "delta_theta": the_plan.target.delta_theta, "c": the_plan.target.c,
        "terminal_velocity": the_plan.target.terminal_velocity,
        "cost": evaluation["cost"], "plan_cost": None if np.isnan(the_plan.cost) else the_plan.cost,
        "transition_deviation": evaluation["transition_deviation"],
        "balanced_s": evaluation["balanced_s"],
        **_learner_entry(folder, k),
        "plan_reaches_capture": the_plan.reaches_capture,
    }


def _learner_entry(folder: Path, k: int) -> dict:
    """Trial k's verdicts from the learner history: stalled, why, the plan change, the task
    parameter the search moved for this trial (`searched`), and, on the trial after which
    adjust=auto chose one, that parameter (`chosen`) and each candidate's score."""
    entry = next((h for h in io.read_json(folder / "learner.json")["history"] if h["trial"] == k),
                 {})
    choice = entry.get("choice") or {}
    return {"stalled": entry.get("stalled", False),
            "stall_reasons": ",".join(entry.get("stall_reasons", [])),
            "plan_change": entry.get("plan_change"),
            "searched": entry.get("searched"), "chosen": choice.get("parameter"),
            **{f"choice_score_{name}": score
               for name, score in (choice.get("scores") or {}).items()}}


def summarize(config: Config, job: Path, n_trials: int) -> dict:
    """summary.json and the DVC metrics file of a job from its trial folders."""
    trials = [s for k in range(1, n_trials + 1) if (s := trial_summary(config, job, k))]
    success = next((t["trial"] for t in trials if t["success"]), None)
    summary = {
        "config": config.as_dict(), "config_digest": config.digest(),
        "code_digest": code_digest(),
        "success": success is not None, "trials_to_success": success, "trials": trials,
    }
    job = Path(job)
    io.write_json(job / "summary.json", summary)
    last = trials[-1] if trials else {}
    io.write_json(job / "metrics.json", {
        "success": summary["success"], "trials_to_success": success,
        "trials_run": len(trials), "final_max_height": last.get("max_height"),
        "final_alpha1": last.get("alpha1"), "final_alpha2": last.get("alpha2"),
        "final_delta_theta": last.get("delta_theta"), "final_c": last.get("c"),
        "final_terminal_velocity": last.get("terminal_velocity"),
        "imitation_max_height": trials[0]["max_height"] if trials else None,
    })
    return summary


def run_trials(config: Config, job: Path) -> dict:
    """The trial loop (§6): fit -> plan -> execute -> evaluate until success or trials.max."""
    job = Path(job)
    swing_path, balance_path = demonstrate(config, job)
    ingest(config, job, swing_path, balance_path)
    for k in range(1, config.trials.max + 1):
        fit(config, job, k)
        plan(config, job, k)
        execute(config, job, k)
        evaluate(config, job, k)
        # A test may hold the job here, trial k's outputs staged (pipeline.pause); else a no-op.
        pause_point("trial_done")
        if _previous(job, k + 1).succeeded:
            break
    return summarize(config, job, config.trials.max)

