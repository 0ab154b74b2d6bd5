"""Direct task-level learning (§6.3): the binary search on Δθ, the terminal velocity or c."""

from __future__ import annotations

from dataclasses import replace

from stages.evaluate.adjust import AdjustSettings, Chooser
from stages.evaluate.energy import arrival_miss, energy_direction
from stages.evaluate.stall import plan_change, stall_reasons
from stages.evaluate.updates import Bisection, SecantSettings, bisection, secant, signed_miss
from stages.vocabulary import (
    SLOWEST_C,
    Evaluation,
    LearnerState,
    Plan,
    TaskModel,
    TrialRecord,
    task_parameters,
)

# The values a searched task parameter cannot reach: c at or below SLOWEST_C has no pace.
SEARCH_FLOOR = {"c": SLOWEST_C}


def search_floor(name: str, plan: Plan) -> float | None:
    """The value task parameter `name` must stay above (None: none): for c, the pace's floor
    less the share of the pace the planner chose (`Target.base_c`)."""
    floor = SEARCH_FLOOR.get(name)
    return None if floor is None else floor - plan.target.base_c


def next_learner_state(
    state: LearnerState,
    trial: int,
    plan: Plan,
    model: TaskModel,
    record: TrialRecord,
    evaluation: Evaluation,
    adjust: AdjustSettings,
    capture_angle: float,
    chooser: Chooser | None = None,
    pendulum_length: float | None = None,
) -> LearnerState:
    """What the next trial starts from: history, and the next value of the binary search (§6.3).

    The searched task parameter is the LearnerState field named by the strategy (`delta_theta`,
    `terminal_velocity` or `c`), or for `auto` the one `chooser` picks when the search starts.
    Once learning stalls it starts (+ after an undershoot: more energy) and moves as
    `adjust.update` says (`stages.evaluate.updates`): bisection starts at +-`initial` and steps
    by `step` until one value is known to undershoot and another to overshoot, then bisects;
    the secant sizes every move by the realised minus the aimed energy of the pendulum at the
    plan's end as the learner sees it (`arrival_miss`; bisection where there is none). The
    searched c adds to the pace the planner chose (`Target.base_c`), which the whole pace's
    floor then bounds.
    """
    missed = arrival_miss(plan, record, pendulum_length)
    entry = {
        "trial": trial, "kind": plan.kind, "success": evaluation.success,
        "outcome": evaluation.outcome, "max_height": evaluation.max_height,
        "alpha1": model.alpha1, "alpha2": model.alpha2,
        "plan_change": plan_change(plan, state.last_plan),
        **task_parameters(state), "searched": state.searched,
        "stalled": False, "stall_reasons": [],
        "arrival_miss": missed,
    }
    history = [*state.history, entry]
    if plan.kind == "planned":
        state = replace(state, last_plan=plan.accel.tolist())
    if evaluation.success:
        return replace(state, succeeded=True, history=history)
    if plan.kind == "planned" and not state.adjusting:
        entry["stall_reasons"] = stall_reasons(history, adjust)
        entry["stalled"] = bool(entry["stall_reasons"])
    if adjust.strategy == "none" or plan.kind != "planned":
        return replace(state, history=history)
    direction = energy_direction(record, evaluation, capture_angle, pendulum_length)
    if not state.adjusting:
        if not entry["stalled"]:
            return replace(state, history=history)
        name = adjust.strategy
        if name == "auto":
            if chooser is None:
                raise ValueError("adjust=auto needs a chooser to pick the task parameter")
            choice = chooser(direction)
            name = choice.parameter
            entry["choice"] = {"parameter": name, "scores": dict(choice.scores),
                               "details": dict(choice.details)}
        search = adjust.search(name)
        value = getattr(state, name)
        low, high = (value, None) if direction > 0 else (None, value)
        state = replace(state, adjusting=True, searched=name, step=search.step, low=low,
                        high=high, history=history)
        if adjust.update == "bisection" or missed is None:
            first = direction * search.initial
            floor = search_floor(name, plan)
            if floor is not None and first <= floor:
                first = 0.5 * (value + floor)  # halfway to the floor, never past it
            return replace(state, **{name: first})
    else:
        name = state.searched
        value = getattr(state, name)
        state = replace(state, history=history)
    floor = search_floor(name, plan)
    if adjust.update == "bisection" or missed is None:
        moved = bisection(Bisection(value, state.step, state.low, state.high), direction, floor)
        return replace(state, step=float(moved.step), low=moved.low, high=moved.high,
                       **{name: float(moved.value)})
    search = adjust.search(name)
    limits = SecantSettings(max_step=search.initial, min_step=search.min_step,
                            tolerance=adjust.tolerance, slope=search.slope)
    points = [*map(tuple, state.tried), (value, signed_miss(missed, direction,
                                                            adjust.tolerance))]
    following = secant(points, direction, limits, floor)
    return replace(state, tried=[list(p) for p in points], **{name: float(following)})
