"""The stage's plans: the optimised swing-up, and trial 1's imitation of the demonstration."""

from __future__ import annotations

import functools
from dataclasses import replace

import numpy as np
from threadpoolctl import ThreadpoolController

from stages.plan.hand import hand_motion
from stages.plan.problem import PlanProblem, plan_problem
from stages.plan.rollout import rollout
from stages.plan.settings import PlannerSettings
from stages.plan.solver import optimise_knots
from stages.task import in_capture_region
from stages.vocabulary import Plan, Target, TaskModel


def catch_exceeded(problem: PlanProblem, knots: np.ndarray, settings: PlannerSettings) -> bool:
    """Whether the catch of the hand these knots hand over leaves the workspace less its margin.

    The catch is the balance controller's (`settings.catch_response`).
    """
    if not settings.catch_response:
        return False
    hand = rollout(problem.predict, problem.start, problem.hand_basis @ knots).states[-1, 2:]
    reach = np.array(settings.catch_response) @ hand
    return bool(np.abs(reach).max() > settings.hand_limit)


def plan_swing_up(
    model: TaskModel, target: Target, start: np.ndarray, settings: PlannerSettings,
    rows: np.ndarray | None = None, last_accel: np.ndarray | None = None,
) -> Plan:
    """Stage `plan`: the locally optimal hand trajectory on `model`, seeded with the demo.

    The seed is the target's demonstrated hand motion (`Target.accel`).

    `rows` is the training database a nonparametric model answers its queries from;
    `last_accel` the hand motion of the last trial, for the step trust region.
    """
    # One BLAS thread: the planner's factorisations and products are of small or tall, thin
    # matrices, which threads do not speed up, and with more threads than free cores (a
    # sweep's workers on a busy machine) each of them is many times slower.
    with _blas_threads().limit(limits=1, user_api="blas"):
        # The catch term (`catch_response`) only once the plan without it would run the catch
        # out of the workspace: a minimum without it that keeps the catch inside is one with it
        # (the term is zero there), and the stiff term met on the way holds the solver along its
        # boundary, to the same optimum in several times the evaluations.
        problem = plan_problem(model, target, start, replace(settings, catch_response=()),
                               rows, last_accel)
        # Unbounded first only for Eq. 1, which holds everywhere: MINPACK's first trust region
        # is 100 times the knots' size, and sends the nonparametric plan's queries far from the
        # data, to the same optimum in several times the evaluations.
        unbounded_first = model.kind == "parametric"
        knots, cost, iterations = optimise_knots(problem.system, problem.seed,
                                                 settings.accel_limit, settings.max_iterations,
                                                 unbounded_first=unbounded_first)
        if catch_exceeded(problem, knots, settings):
            problem = plan_problem(model, target, start, settings, rows, last_accel)
            knots, cost, more = optimise_knots(
                problem.system, knots, settings.accel_limit,
                max(settings.max_iterations - iterations, 1), unbounded_first=unbounded_first)
            iterations += more
        # The knots are bounded, the cubic spline between them can overshoot: never plan
        # beyond it.
        accel = np.clip(problem.basis @ knots, -settings.accel_limit, settings.accel_limit)
        hand = accel if model.servo is None else hand_motion(model.servo, accel)
        states = rollout(problem.predict, problem.start, hand).states
    return Plan(
        kind="planned", accel=accel, states=states, target=target, knots=knots, cost=cost,
        iterations=iterations,
        reaches_capture=bool(in_capture_region(states[-1], settings.capture_angle,
                                               settings.capture_velocity)),
    )


def imitation_plan(target: Target) -> Plan:
    """Trial 1 (§3): follow the demonstrated hand motion; the 'plan' is the demonstration."""
    return Plan(
        kind="imitation", accel=target.accel.copy(), states=target.states.copy(),
        target=target, knots=np.empty(0), cost=float("nan"), iterations=0,
        reaches_capture=True,
    )


@functools.cache
def _blas_threads() -> ThreadpoolController:
    """The process's BLAS thread pools, found once: a lookup is slow next to a plan."""
    return ThreadpoolController()
