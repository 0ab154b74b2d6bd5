"""The plan against CasADi/IPOPT on real planning problems, and its growth with the horizon."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from pipeline.bench.timing import growth, timed_side_by_side
from pipeline.config import Config, compose
from pipeline.steps.fit import fit
from pipeline.steps.loop import run_step
from pipeline.steps.plan import planning_inputs
from pipeline.steps.sequence import JOB_STEPS, TRIAL_STEPS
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
