"""`python -m pipeline.bench`: the speed of planning, simulation and whole jobs, side by side.

The yardsticks are what a user would otherwise reach for, measured in the same process on the
same problem: CasADi with IPOPT (multiple shooting, exact AD Hessians) for the plan, and bare
`mujoco.mj_step` for the simulation. Timings are medians over repeats after a warm-up, a
method and its yardstick alternately (so both see the same load). Writes
`outputs/bench.json` (or `--output`) and prints a table. CasADi is a benchmark-only extra:
`pip install -e '.[bench]'`.

    python -m pipeline.bench            # the full benchmark (minutes)
    python -m pipeline.bench --readme   # the same, its table written into README.md
    python -m pipeline.bench --quick    # fewer repeats, smaller growth runs, no sweep or DVC

The plan problems are real ones: trial 1 (imitation) runs through the pipeline's own steps,
and the bench times the planning of trial 2 on the model fitted to it. IPOPT solves the
identical problem: the same Eq. 1 model, Eq. 6 residuals (state, transition, effort and
workspace terms), horizon, knot parameterisation of the hand acceleration, bounds and seed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import yaml
from threadpoolctl import threadpool_limits

from pipeline import atomic, io
from pipeline.config import Config, compose
from pipeline.dvc_stages import UNROLLED_TRIALS
from pipeline.machine import describe, machine
from pipeline.motion_cache import CACHE as MOTION_CACHE
from pipeline.progress import progress
from pipeline.project import PROJECT_ROOT, project_commit
from pipeline.seeds import TRIAL_SEED, rng_for
from pipeline.settings.execute import execution as execution_settings
from pipeline.settings.robot import robot as robot_settings
from pipeline.steps import layout
from pipeline.steps.fit import fit
from pipeline.steps.loop import run_step
from pipeline.steps.plan import planning_inputs
from pipeline.steps.sequence import JOB_STEPS, STEPS, TRIAL_STEPS
from stages.execute.trial import execute
from stages.execute.world import build_world
from stages.fit.nonparametric import LWR_PERIODIC
from stages.plan.problem import plan_problem
from stages.plan.rollout import rollout
from stages.plan.settings import PlannerSettings
from stages.plan.swing_up import plan_swing_up
from stages.plan.target import adjusted_target
from stages.task import START
from stages.vocabulary import (
    FRAME_DT,
    GRAVITY,
    Demonstration,
    Plan,
    Target,
    TaskModel,
    task_parameters,
)

MISSING_CASADI = ("pipeline.bench needs CasADi for its IPOPT yardstick: "
                  "pip install -e '.[bench]'")
SWEEP = ["model=parametric,nonparametric", "demo=one_pump,two_pump", "adjust=delta_theta,c"]


def timed(call: Callable[[], object], repeats: int, warmup: int = 1) -> tuple[float, object]:
    """Median wall time (s) of `call` over `repeats` runs after `warmup` runs, and its result."""
    result = None
    for _ in range(warmup):
        result = call()
    times = []
    for _ in range(repeats):
        begin = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - begin)
    return statistics.median(times), result


def timed_side_by_side(first: Callable[[], object], second: Callable[[], object],
                       repeats: int) -> tuple[tuple[float, object], tuple[float, object]]:
    """`timed` for two calls run alternately, so that both see the same load on the machine."""
    results = [first(), second()]  # warm-up
    times: tuple[list[float], list[float]] = ([], [])
    for _ in range(repeats):
        for i, call in enumerate((first, second)):
            begin = time.perf_counter()
            results[i] = call()
            times[i].append(time.perf_counter() - begin)
    return ((statistics.median(times[0]), results[0]),
            (statistics.median(times[1]), results[1]))


# ---------------------------------------------------------------------------------------------
# The planning problems


@dataclass(frozen=True)
class PlanningCase:
    """Trial 2's planning problem after a real trial 1: config, model, target, data."""

    config: Config
    job: Path
    demo: Demonstration
    target: Target
    model: TaskModel
    rows: np.ndarray
    last_accel: np.ndarray
    settings: PlannerSettings  # made once: the robot's limits come from its compiled model


def planning_case(overrides: list[str], work: Path) -> PlanningCase:
    """Run trial 1 (imitation) with the pipeline's steps, fit trial 2's model; its problem."""
    config = compose(["tracking=off", *overrides])
    job = work / "_".join(o.replace("=", "-") for o in overrides)
    for step in JOB_STEPS:
        run_step(step, config, job)
    for step in TRIAL_STEPS:
        run_step(step, config, job, 1)
    fit(config, job, 2)
    inputs = planning_inputs(config, job, 2)
    return PlanningCase(
        config=config, job=job, demo=inputs.demo,
        target=adjusted_target(inputs.demo, **task_parameters(inputs.learner)),
        model=inputs.model, rows=inputs.rows, last_accel=inputs.last_accel,
        settings=inputs.settings,
    )


def our_plan(case: PlanningCase) -> Plan:
    """The pipeline's planner on the case."""
    return plan_swing_up(case.model, case.target, START, case.settings, case.rows,
                         case.last_accel)


def ipopt_solver(case: PlanningCase) -> tuple[Callable[[], tuple[np.ndarray, int, str]],
                                              Any]:
    """CasADi/IPOPT multiple shooting on the identical Eq. 1 / Eq. 6 problem over the knots.

    Decision variables: the spline knots (bounded by the acceleration limit, as ours) and the
    states of frames 1..N, tied by the Eq. 1 step as equality constraints; the objective is
    the squared sum of the same residuals as ours; exact Hessians by CasADi's AD.
    Returns (solve(x0) -> (knots, iterations, status), initial guess from our seed).
    """
    import casadi as ca  # an optional extra (`.[bench]`): `main` checks for it first

    settings = case.settings
    problem = plan_problem(case.model, case.target, START, settings, case.rows, case.last_accel)
    n, p = problem.basis.shape
    a1, a2 = case.model.alpha1, case.model.alpha2
    lead = 0.5 * FRAME_DT if case.model.angle_at == "mid_frame" else 0.0
    h = FRAME_DT
    q = ca.SX.sym("q", p)
    frames = ca.SX.sym("X", 4, n)
    accel = ca.mtimes(ca.DM(problem.basis), q)
    reward = settings.reward
    w_state = ca.DM(np.sqrt(reward.state))
    limit = settings.hand_limit
    ws = math.sqrt(settings.workspace_weight)
    target = case.target.states
    previous = ca.DM(START)
    gaps, residuals = [], []
    for k in range(n):
        theta, theta_dot, x, x_dot = (previous[i] for i in range(4))
        angle = theta + lead * theta_dot
        theta_dot_next = (1 - a1) * theta_dot + a2 * (ca.sin(angle)
                                                      + accel[k] * ca.cos(angle) / GRAVITY)
        step = ca.vertcat(theta + 0.5 * h * (theta_dot + theta_dot_next), theta_dot_next,
                          x + h * x_dot + 0.5 * h * h * accel[k], x_dot + h * accel[k])
        state = frames[:, k]
        gaps.append(state - step)
        residuals.append((state - ca.DM(target[k + 1])) * w_state)
        stop = state[2] + state[3] * ca.fabs(state[3]) / (2 * settings.braking_accel)
        residuals.append(ws * ca.fmax(ca.fabs(stop) - limit, 0))
        previous = state
    residuals.append((frames[:, n - 1] - ca.DM(target[n])) * ca.DM(np.sqrt(reward.transition)))
    if settings.catch_response:  # the catch of the handed-over hand, as ours
        reach = ca.mtimes(ca.DM(np.array(settings.catch_response)), frames[2:, n - 1])
        residuals.append(ws * ca.fmax(ca.fabs(reach) - limit, 0))
    residuals.append(accel * math.sqrt(reward.control))
    objective = ca.sumsqr(ca.vertcat(*residuals))
    variables = ca.vertcat(q, ca.reshape(frames, -1, 1))
    solver = ca.nlpsol("ipopt_plan", "ipopt", {"x": variables, "f": objective,
                                               "g": ca.vertcat(*gaps)},
                       {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                        "ipopt.max_iter": 3000})
    seed_states = rollout(problem.predict, START, problem.hand_basis @ problem.seed).states[1:]
    x0 = np.concatenate([problem.seed, seed_states.ravel()])
    bound = problem.bound
    lower = np.r_[np.full(p, -bound), np.full(4 * n, -np.inf)]
    upper = np.r_[np.full(p, bound), np.full(4 * n, np.inf)]

    def solve() -> tuple[np.ndarray, int, str]:
        """One IPOPT solve from the seed, on one BLAS thread (as our planner's solver)."""
        with threadpool_limits(1, user_api="blas"):
            found = solver(x0=x0, lbx=lower, ubx=upper, lbg=0, ubg=0)
        stats = solver.stats()
        return (np.asarray(found["x"]).ravel()[:p], int(stats["iter_count"]),
                str(stats["return_status"]))

    return solve, problem


def bench_parametric(case: PlanningCase, name: str, repeats: int) -> dict:
    """Our plan against IPOPT on one parametric problem: times, costs, iterations, ratios."""
    build_begin = time.perf_counter()
    solve, problem = ipopt_solver(case)
    build_s = time.perf_counter() - build_begin
    (ours_s, plan), (ipopt_s, (knots, ipopt_iterations, status)) = timed_side_by_side(
        lambda: our_plan(case), solve, repeats)
    # Both costs by the same residual code, at each method's knots (IPOPT's states agree with
    # a rollout of its knots to its constraint tolerance).
    ours_cost, ipopt_cost = problem.cost(plan.knots), problem.cost(knots)
    return {
        f"plan_parametric_{name}_ms": 1e3 * ours_s,
        f"ipopt_parametric_{name}_ms": 1e3 * ipopt_s,
        f"ipopt_build_{name}_ms": 1e3 * build_s,
        f"plan_parametric_{name}_cost": ours_cost,
        f"ipopt_parametric_{name}_cost": ipopt_cost,
        f"plan_parametric_{name}_evaluations": plan.iterations,
        f"ipopt_parametric_{name}_iterations": ipopt_iterations,
        f"ipopt_parametric_{name}_status": status,
        f"plan_parametric_{name}_frames": int(problem.basis.shape[0]),
        f"plan_vs_ipopt_time_ratio{'' if name == 'one_pump' else '_' + name}": ours_s / ipopt_s,
        f"plan_vs_ipopt_cost_ratio{'' if name == 'one_pump' else '_' + name}":
            ours_cost / ipopt_cost,
    }


def bench_nonparametric(case: PlanningCase, parametric: PlanningCase, repeats: int) -> dict:
    """The nonparametric plan on the one-pump problem (database from a real trial 1), side by
    side with the parametric plan of the same demonstration."""
    (seconds, plan), (parametric_s, _) = timed_side_by_side(
        lambda: our_plan(case), lambda: our_plan(parametric), repeats)
    return {"plan_nonparametric_one_pump_ms": 1e3 * seconds,
            "plan_nonparametric_one_pump_evaluations": plan.iterations,
            "plan_nonparametric_one_pump_cost": plan.cost,
            "plan_nonparametric_database_rows": int(len(case.rows)),
            "plan_nonparametric_vs_parametric_ratio": seconds / parametric_s}


def delayed(demo: Demonstration, frames: int) -> Demonstration:
    """The demonstration's swing-up after hanging still, so that it lasts `frames` frames.

    The same swing-up on a longer horizon: the plan's problem is as hard, only longer.
    """
    wait = frames - demo.transition
    states = np.vstack([np.repeat(demo.swing_states[:1], wait, axis=0), demo.swing_states])
    accel = np.r_[np.zeros(wait), demo.swing_accel, 0.0]
    return Demonstration(source=f"{demo.source} after {wait} frames at rest",
                         t=np.arange(frames + 1) * FRAME_DT, states=states, accel=accel,
                         transition=frames)


def bench_horizons(case: PlanningCase, horizons: tuple[int, ...], repeats: int) -> dict:
    """Plan time (parametric, ours and IPOPT's) at the given horizons (frames), and its growth."""
    result, points, ipopt_points = {}, [], []
    for frames in horizons:
        demo = delayed(case.demo, frames)
        longer = dataclasses.replace(case, demo=demo, target=adjusted_target(demo, 0.0, 0.0),
                                     last_accel=demo.swing_accel)
        solve, _ = ipopt_solver(longer)
        (seconds, plan), (ipopt_s, _) = timed_side_by_side(lambda c=longer: our_plan(c), solve,
                                                           repeats)
        result[f"plan_ms_horizon_{frames}"] = 1e3 * seconds
        result[f"plan_evaluations_horizon_{frames}"] = plan.iterations
        result[f"plan_ms_per_evaluation_horizon_{frames}"] = 1e3 * seconds / plan.iterations
        result[f"ipopt_ms_horizon_{frames}"] = 1e3 * ipopt_s
        points.append((frames, seconds, seconds / plan.iterations))
        ipopt_points.append((frames, ipopt_s))
    result["plan_time_horizon_exponent"] = growth(points, 1)
    result["plan_time_per_evaluation_horizon_exponent"] = growth(points, 2)
    result["ipopt_time_horizon_exponent"] = growth(ipopt_points, 1)
    return result


def growth(points: list[tuple], column: int) -> float:
    """The exponent b of a power law t = a n^b fitted through the first and last point."""
    (n0, *first), (n1, *last) = points[0], points[-1]
    return math.log(last[column - 1] / first[column - 1]) / math.log(n1 / n0)


def synthetic_rows(n: int, model: TaskModel, rng: np.random.Generator) -> tuple:
    """n LWR training points spread over the swing-up's states, targets from Eq. 1 plus noise."""
    low = np.array([-np.pi, -12.0, -0.45, -2.5, -30.0])
    inputs = rng.uniform(low, -low, size=(n, 5))
    theta = inputs[:, 0] + 0.5 * FRAME_DT * inputs[:, 1]
    change = (-model.alpha1 * inputs[:, 1]
              + model.alpha2 * (np.sin(theta) + inputs[:, 4] * np.cos(theta) / GRAVITY))
    return inputs, change + rng.normal(0.0, 0.05, n)


def bench_lwr(sizes: tuple[int, ...], queries: int) -> dict:
    """LWR single-query time (as the planner's rollout asks) at database sizes `sizes`.

    Bandwidths shrink with the data at the kernel-regression rate (Silverman's rule,
    spread * (4 / (d + 2) n)^(1 / (d + 4))), as cross-validation picks them on denser data; at
    a fixed bandwidth the neighbours of a query, and its time, grow in proportion to the data
    (reported too, as `lwr_fixed_bandwidth_query_ms_*`).
    """
    # Only this measurement needs the LWR module, which loads scikit-learn (slow to import).
    from stages.fit.lwr import LocallyWeightedRegression, input_spread

    rng = np.random.default_rng(0)
    eq1 = TaskModel(kind="parametric", alpha1=0.007, alpha2=0.57, n_frames=0)
    result, points, fixed_points = {}, [], []
    dims = 5
    fixed = None
    for n in sizes:
        inputs, targets = synthetic_rows(n, eq1, rng)
        spread = input_spread(inputs, LWR_PERIODIC)
        rate = spread * (4.0 / ((dims + 2) * n)) ** (1.0 / (dims + 4))
        fixed = rate if fixed is None else fixed
        probe = synthetic_rows(queries, eq1, np.random.default_rng(1))[0]
        for bandwidths, store, label in ((rate, points, ""), (fixed, fixed_points, "fixed_")):
            estimator = LocallyWeightedRegression(bandwidths=tuple(bandwidths),
                                                  periodic=LWR_PERIODIC, ridge=1e-5,
                                                  affine_in=4)
            fit_begin = time.perf_counter()
            estimator.fit(inputs, targets)
            fit_s = time.perf_counter() - fit_begin

            def ask(e=estimator, probe=probe) -> int:
                """Every probe as a single query; the total neighbours within the cutoff."""
                return sum(int(e.local_fit(probe[i:i + 1]).support.size) for i in range(queries))

            seconds, _ = timed(ask, 3)
            neighbours = np.mean([len(f) for f in estimator.tree_.query_ball_point(
                estimator.embed(probe), estimator.cutoff)])
            key = f"{n // 1000}k"
            result[f"lwr_{label}query_ms_{key}"] = 1e3 * seconds / queries
            result[f"lwr_{label}neighbours_{key}"] = float(neighbours)
            if not label:
                result[f"lwr_fit_ms_{key}"] = 1e3 * fit_s
            store.append((n, seconds))
    result["lwr_query_size_exponent"] = growth(points, 1)
    result["lwr_fixed_bandwidth_query_size_exponent"] = growth(fixed_points, 1)
    return result


# ---------------------------------------------------------------------------------------------
# Simulation


def bench_executor(case: PlanningCase, plan, repeats: int) -> dict:
    """Our executor (servo, vision, filter, switch logic) against bare mj_step on its model."""
    config = case.config
    balance = io.load_balance(case.job / layout.model(2))
    run = execution_settings(config)
    robot = robot_settings(config)
    world = build_world(robot)
    frames = plan.accel.size + int(round(run.balance_s / FRAME_DT))
    physics_steps = frames * world.substeps
    model, data = world.model, world.data

    def bare() -> None:
        """The same number of physics steps with nothing else."""
        world.reset()
        step = mujoco.mj_step
        for _ in range(physics_steps):
            step(model, data)

    (seconds, record), (bare_s, _) = timed_side_by_side(
        lambda: execute(robot, plan.accel, balance, run, rng_for(config, TRIAL_SEED, 2), world),
        bare, repeats)
    assert record.t.size - 1 == frames
    executor_rate, bare_rate = physics_steps / seconds, physics_steps / bare_s
    return {"executor_trial_ms": 1e3 * seconds, "executor_frames": frames,
            "executor_frames_per_s": frames / seconds,
            "executor_physics_steps_per_s": executor_rate,
            "mj_step_steps_per_s": bare_rate,
            "executor_vs_mj_step_ratio": executor_rate / bare_rate}


# ---------------------------------------------------------------------------------------------
# Whole jobs, sweeps, imports (each in its own process, as a user runs them)


def _run(command: list[str], env: dict[str, str], cwd: Path = PROJECT_ROOT
         ) -> tuple[float, int, float]:
    """Run a command: (wall s, exit status, peak resident memory of the process in MB)."""
    begin = time.perf_counter()
    process = subprocess.Popen(command, cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    seconds = time.perf_counter() - begin
    process.returncode = os.waitstatus_to_exitcode(status)
    if process.returncode != 0:
        error = process.stderr.read().decode(errors="replace").strip().splitlines()
        raise RuntimeError(f"{' '.join(command)} failed ({process.returncode}): "
                           f"{error[-1] if error else ''}")
    process.stderr.close()
    return seconds, process.returncode, usage.ru_maxrss / 1024.0


def user_env() -> dict[str, str]:
    """The environment a user's shell gives a job: the venv's commands first on PATH."""
    return {**os.environ, "MPLBACKEND": "Agg", "DVC_NO_ANALYTICS": "1",
            "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}


def bench_jobs(work: Path, repeats: int, quick: bool) -> dict:
    """The default job with tracking off and on, alternately, and the 8-job sweep (2 workers).

    The tracking-off job's own `timings.json` gives its learning compute (fit, plan, execute,
    evaluate, imports not counted): the overhead ratio is the job's wall time over that.
    """
    env = user_env()
    store = [f"tracking.uri=sqlite:///{work / 'mlflow.db'}", "tracking.skip_finished=false"]
    app = [sys.executable, "-m", "pipeline.run"]
    kinds = {"off": ["tracking=off"], "on": store}
    walls: dict[str, list[float]] = {"off": [], "on": []}
    peaks, compute = [], []
    warmup = 0 if quick else 1  # a round that creates the store and the demonstrator's cache
    for i in range(warmup + repeats):
        for kind, overrides in kinds.items():
            folder = work / f"job-{kind}" / str(i)
            wall, _, peak = _run([*app, f"hydra.run.dir={folder}", *overrides], env)
            if i < warmup:
                continue
            walls[kind].append(wall)
            peaks.append(peak)
            if kind == "off":
                compute.append(io.read_json(folder / layout.TIMINGS)["compute_s"])
    job_s, untracked_s = statistics.median(walls["on"]), statistics.median(walls["off"])
    compute_s = statistics.median(compute)
    result = {"default_job_s": job_s, "default_job_untracked_s": untracked_s,
              "default_job_compute_s": compute_s,
              "default_job_overhead_ratio": untracked_s / compute_s,
              "tracking_cost_ratio": job_s / untracked_s, "default_job_peak_mb": max(peaks)}
    if quick:
        return result
    sweep_s, _, _ = _run([*app, "-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2",
                          *SWEEP, f"hydra.sweep.dir={work / 'sweep'}", *store], env)
    return {**result, "sweep8_s": sweep_s, "sweep8_vs_jobs_ratio": sweep_s / (8 * job_s / 2)}


def copy_project(target: Path) -> Path:
    """The project's files (tracked and not ignored) and its demonstrator cache, in a fresh
    git repository at `target`: what a clone with the venv installed holds."""
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"],
                            cwd=PROJECT_ROOT, capture_output=True, check=True).stdout
    for name in filter(None, listed.decode().split("\0")):
        source = PROJECT_ROOT / name
        if source.is_file():
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target / name)
    if MOTION_CACHE.is_dir():
        shutil.copytree(MOTION_CACHE, target / MOTION_CACHE.relative_to(PROJECT_ROOT))
    _commit_all(target)
    return target


def _commit_all(repo: Path) -> None:
    """`git init` (if needed) and commit everything in `repo`."""
    git = ["git", "-c", "user.name=bench", "-c", "user.email=bench@localhost"]
    for command in (["init", "-q"], ["add", "-A"], ["commit", "-qm", "bench"]):
        subprocess.run([*git, *command], cwd=repo, check=True, capture_output=True)


def noop_pipeline(target: Path, stages: int) -> Path:
    """A DVC repository of `stages` chained stages that do nothing but write their output."""
    target.mkdir(parents=True)
    subprocess.run(["git", "init", "-q"], cwd=target, check=True)
    subprocess.run([str(Path(sys.executable).parent / "dvc"), "init", "-q"], cwd=target,
                   check=True)
    chain = {f"s{i}": {"cmd": f"echo {i} > s{i}.txt", "deps": [f"s{i - 1}.txt"] if i else [],
                       "outs": [f"s{i}.txt"]} for i in range(stages)}
    (target / "dvc.yaml").write_text(yaml.safe_dump({"stages": chain}, sort_keys=False))
    _commit_all(target)
    return target


def bench_dvc(work: Path) -> dict:
    """`dvc repro -f` of the default pipeline in a copy of the project, against DVC's own cost:
    `dvc repro -f` of as many no-op stages, one after the other, each after a first
    `dvc repro` of its repository (the store, DVC's state)."""
    env = user_env()
    dvc = str(Path(sys.executable).parent / "dvc")
    stages = len(JOB_STEPS) + len(TRIAL_STEPS) * UNROLLED_TRIALS + 1  # and the report
    repos = {"repro": copy_project(work / "dvc-project"),
             "floor": noop_pipeline(work / "dvc-floor", stages)}
    for repo in repos.values():
        _run([dvc, "repro"], env, repo)
    seconds = {name: _run([dvc, "repro", "-f"], env, repo)[0] for name, repo in repos.items()}
    return {"dvc_repro_s": seconds["repro"], "dvc_floor_s": seconds["floor"],
            "dvc_stages": stages}


def entry_points() -> dict[str, str]:
    """What each DVC stage's process imports before its work (`python -m pipeline.dvc_stages
    STAGE` loads its steps' modules), and the app's `python -m pipeline.run`."""
    steps = {name: f"import pipeline.dvc_stages, {step.module}" for name, step in STEPS.items()}
    return {**steps, "report": "import pipeline.dvc_report", "run": "import pipeline.run"}


def bench_imports(repeats: int) -> dict:
    """Import time of every DVC stage's entry point in a fresh interpreter (median), the worst."""
    result = {}
    for name, statement in entry_points().items():
        code = f"import time; t = time.perf_counter(); {statement}; print(time.perf_counter() - t)"
        times = [float(subprocess.run([sys.executable, "-c", code], cwd=PROJECT_ROOT,
                                      capture_output=True, text=True, check=True).stdout)
                 for _ in range(repeats)]
        result[f"import_{name}_s"] = statistics.median(times)
    result["import_max_s"] = max(result.values())
    return result


# ---------------------------------------------------------------------------------------------
# Report

TABLE = (  # key, label, unit, target
    ("plan_parametric_one_pump_ms", "plan, parametric, one-pump", "ms", None),
    ("ipopt_parametric_one_pump_ms", "CasADi/IPOPT multiple shooting, one-pump", "ms", None),
    ("plan_vs_ipopt_time_ratio", "plan / IPOPT time, one-pump", "", "<= 1.0"),
    ("plan_vs_ipopt_cost_ratio", "plan / IPOPT cost, one-pump", "", "<= 1.01"),
    ("plan_parametric_two_pump_ms", "plan, parametric, two-pump", "ms", None),
    ("ipopt_parametric_two_pump_ms", "CasADi/IPOPT multiple shooting, two-pump", "ms", None),
    ("plan_vs_ipopt_time_ratio_two_pump", "plan / IPOPT time, two-pump", "", "<= 1.0"),
    ("plan_vs_ipopt_cost_ratio_two_pump", "plan / IPOPT cost, two-pump", "", "<= 1.01"),
    ("plan_nonparametric_one_pump_ms", "plan, nonparametric, one-pump", "ms", "< 100"),
    ("plan_nonparametric_vs_parametric_ratio", "plan, nonparametric / parametric, one-pump", "",
     "<= 3"),
    ("executor_frames_per_s", "executor", "frames/s", None),
    ("mj_step_steps_per_s", "bare mj_step", "steps/s", None),
    ("executor_vs_mj_step_ratio", "executor / mj_step physics steps per s", "", ">= 0.3"),
    ("default_job_s", "one default job, tracking on", "s", "< 10"),
    ("default_job_untracked_s", "one default job, tracking off", "s", None),
    ("default_job_compute_s", "its learning compute (fit, plan, execute, evaluate)", "s", None),
    ("default_job_overhead_ratio", "job (tracking off) / its compute", "", "<= 2.5"),
    ("tracking_cost_ratio", "job tracking on / off", "", "<= 1.5"),
    ("default_job_peak_mb", "peak memory of a job", "MB", None),
    ("dvc_repro_s", "`dvc repro -f` of the default pipeline", "s", None),
    ("dvc_floor_s", "`dvc repro -f` of as many no-op stages", "s", None),
    ("dvc_repro_overhead_ratio", "(dvc repro - no-op floor) / default job", "", "<= 2"),
    ("sweep8_s", "8-job sweep, joblib, 2 workers", "s", "< 60"),
    ("sweep8_vs_jobs_ratio", "sweep / (8 default jobs / 2 workers)", "", "<= 1.2"),
    ("import_max_s", "slowest stage entry point import", "s", "< 1.5"),
    ("plan_ms_horizon_75", "plan, horizon 75 frames", "ms", None),
    ("plan_ms_horizon_150", "plan, horizon 150 frames", "ms", None),
    ("plan_ms_horizon_300", "plan, horizon 300 frames", "ms", None),
    ("plan_time_horizon_exponent", "plan time ~ horizon^b", "b", "~1"),
    ("plan_time_per_evaluation_horizon_exponent", "plan time per evaluation ~ horizon^b", "b",
     "~1"),
    ("ipopt_time_horizon_exponent", "IPOPT time ~ horizon^b", "b", None),
    ("lwr_query_ms_1k", "LWR query, 1k points", "ms", None),
    ("lwr_query_ms_10k", "LWR query, 10k points", "ms", None),
    ("lwr_query_ms_100k", "LWR query, 100k points", "ms", None),
    ("lwr_query_size_exponent", "LWR query time ~ size^b", "b", "< 1"),
    ("lwr_fixed_bandwidth_query_size_exponent", "same, bandwidth fixed at the 1k one", "b",
     None),
)


def table(results: dict) -> str:
    """The benchmark as a Markdown table (key, value, target)."""
    lines = ["| measure | value | target |", "|---|---|---|"]
    for key, label, unit, target in TABLE:
        value = results.get(key)
        if value is None:
            continue
        shown = f"{value:.3g}" if abs(value) < 1000 else f"{value:,.0f}"
        lines.append(f"| {label} (`{key}`) | {shown} {unit} | {target or ''} |")
    return "\n".join(lines)


README_BEGIN, README_END = "<!-- bench:begin -->", "<!-- bench:end -->"


def readme_section(results: dict) -> str:
    """The README's speed table: the run's commit, date and machine, then `table`."""
    quick = " (--quick)" if results.get("quick") else ""
    return (f"`python -m pipeline.bench`{quick} at commit `{results['commit']}`, "
            f"{results['date']}, on {results['machine']}, bare `mj_step` "
            f"{results['mj_step_steps_per_s']:,.0f} steps/s:\n\n{table(results)}")


def update_readme(readme: Path, section: str) -> None:
    """Replace what stands between the README's bench markers with `section`."""
    text = readme.read_text()
    begin, end = text.index(README_BEGIN) + len(README_BEGIN), text.index(README_END)
    atomic.write_text(readme, f"{text[:begin]}\n{section}\n{text[end:]}")


def run_facts() -> dict:
    """Date, machine and commit of a benchmark run."""
    facts = machine()
    return {"date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"), "cores": facts["cores"],
            "machine": describe(facts), "machine_facts": facts, "commit": project_commit(),
            "python": facts["python"]}


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark, write the JSON file, print the table; exit 2 without CasADi."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.bench")
    parser.add_argument("--quick", action="store_true",
                        help="fewer repeats, smaller growth runs, a sweep of 1-trial jobs")
    parser.add_argument("--output", type=Path, default=PROJECT_ROOT / "outputs" / "bench.json")
    parser.add_argument("--readme", action="store_true",
                        help="also write the table into README.md (between its bench markers)")
    args = parser.parse_args(argv)
    try:
        import casadi  # noqa: F401 (checked before anything runs)
    except ImportError:
        print(MISSING_CASADI, file=sys.stderr)
        return 2
    repeats = 3 if args.quick else 7
    results = {**run_facts(), "quick": args.quick}
    with tempfile.TemporaryDirectory(prefix="swingup-bench-") as tmp:
        work = Path(tmp)
        one = planning_case(["model=parametric", "demo=one_pump"], work)
        two = planning_case(["model=parametric", "demo=two_pump"], work)
        local = planning_case(["model=nonparametric", "demo=one_pump"], work)
        parts: list[Callable[[], dict]] = [
            lambda: bench_parametric(one, "one_pump", repeats),
            lambda: bench_parametric(two, "two_pump", repeats),
            lambda: bench_nonparametric(local, one, repeats),
            lambda: bench_executor(one, our_plan(one), repeats),
            lambda: bench_horizons(one, (75, 150) if args.quick else (75, 150, 300), repeats),
            lambda: bench_lwr((1000, 10000) if args.quick else (1000, 10000, 100000), 75),
            lambda: bench_imports(1 if args.quick else 3),
            lambda: bench_jobs(work, 1 if args.quick else 3, args.quick),
        ]
        if not args.quick:
            parts.append(lambda: bench_dvc(work))
        for measure in progress(parts, "bench parts"):
            results.update(measure())
        if not args.quick:
            results["dvc_repro_overhead_ratio"] = (
                (results["dvc_repro_s"] - results["dvc_floor_s"]) / results["default_job_s"])
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(results, indent=2) + "\n")
    print(f"{results['date']}, {results['machine']}, commit {results['commit']}"
          f"{' (quick)' if args.quick else ''}")
    print(table(results))
    print(f"-> {args.output}")
    if args.readme:
        update_readme(PROJECT_ROOT / "README.md", readme_section(results))
        print(f"-> {PROJECT_ROOT / 'README.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
