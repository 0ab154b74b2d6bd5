"""Direct task-level learning (§6.3): the binary search on Δθ, the terminal velocity or c."""

from __future__ import annotations

from dataclasses import replace

from stages.evaluate.adjust import AdjustSettings, Chooser
from stages.evaluate.energy import energy_direction
from stages.evaluate.stall import plan_change, stall_reasons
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
    It starts at +-`initial` once learning stalls (+ after an undershoot: more energy), steps
    by `step` in the direction the outcome asks for until one value is known to undershoot and
    another to overshoot, then bisects between them.
    """
    entry = {
        "trial": trial, "kind": plan.kind, "success": evaluation.success,
        "outcome": evaluation.outcome, "max_height": evaluation.max_height,
        "alpha1": model.alpha1, "alpha2": model.alpha2,
        "plan_change": plan_change(plan, state.last_plan),
        **task_parameters(state), "searched": state.searched,
        "stalled": False, "stall_reasons": [],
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
        return replace(state, adjusting=True, searched=name, step=search.step, low=low,
                       high=high, history=history, **{name: direction * search.initial})
    name = state.searched
    value = getattr(state, name)
    low, high = state.low, state.high
    if direction > 0:
        low = value if low is None else max(low, value)
    else:
        high = value if high is None else min(high, value)
    if low is not None and high is not None:
        value, step = 0.5 * (low + high), 0.5 * (high - low)
    else:
        value, step = value + direction * state.step, state.step
        floor = SEARCH_FLOOR.get(name)
        if floor is not None and value <= floor:
            value = 0.5 * (getattr(state, name) + floor)  # halfway to the floor, never past it
    return replace(state, step=float(step), low=low, high=high, history=history,
                   **{name: float(value)})
