"""Stage `evaluate`: judge a trial and decide the next task-level adjustment (§6.2, §6.3).

Success is the pendulum staying near upright for several seconds with the hand inside the
workspace. When model-based learning stops making progress (the highest point stops rising,
the model parameters stop changing as in the paper's Table 1, or the plan stops changing as in
its nonparametric runs), direct task-level learning searches a task parameter by binary
search, its direction set by undershoot vs overshoot (for a lost catch, by the energy the
pendulum arrived with: `energy_direction`): the shift of the desired angle at the
planned transition (from 0.5 rad with an initial step of 0.2 rad), the shift of the desired
angular velocity there, or the velocity scaling c of the demonstration (from c = 0.3); or,
with `auto`, the one of them that best explains the observed deviation from the plan
(`stages.evaluate.choice`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from stages.task import Eq6Weights, height_fraction, wrap_angle
from stages.vocabulary import (
    FRAME_DT,
    GRAVITY,
    SLOWEST_C,
    Evaluation,
    LearnerState,
    Plan,
    TaskModel,
    TrialRecord,
    task_parameters,
)


@dataclass(frozen=True)
class EvaluationSettings:
    """Success criterion and Eq. 6 weights for the reported cost."""

    hold_s: float
    success_angle: float
    capture_angle: float
    reward: Eq6Weights


@dataclass(frozen=True)
class SearchSettings:
    """Where the binary search on one task parameter starts (+-initial) and its first step."""

    initial: float
    step: float


@dataclass(frozen=True)
class AdjustSettings:
    """The direct task-level learning strategy (conf/adjust).

    `strategy` is none, auto or the LearnerState field searched (one of TASK_PARAMETERS);
    `candidates` are auto's parameters with their searches (whose first move is also what
    `stages.evaluate.choice` measures the effect of).
    """

    strategy: str
    initial: float
    step: float
    min_height_gain: float
    min_parameter_change: float
    min_plan_change: float = 0.0
    candidates: dict[str, SearchSettings] = field(default_factory=dict)

    def search(self, name: str) -> SearchSettings:
        """The search settings of task parameter `name`."""
        if self.strategy == "auto":
            return self.candidates[name]
        return SearchSettings(self.initial, self.step)


@dataclass(frozen=True)
class ParameterChoice:
    """The task parameter `adjust=auto` searches, and why: a score per candidate (§7).

    `scores` are what the choice maximises; `details` the measurements behind them (per
    candidate, JSON-ready), kept in the learner history.
    """

    parameter: str
    scores: dict[str, float]
    details: dict[str, dict[str, float]] = field(default_factory=dict)


# adjust=auto's choice, given the direction the energy must move (+1 more, -1 less); called
# only when a search starts, as it replans.
Chooser = Callable[[float], ParameterChoice]


# The values a searched task parameter cannot reach: c at or below SLOWEST_C has no pace.
SEARCH_FLOOR = {"c": SLOWEST_C}


def balanced_seconds(record: TrialRecord, success_angle: float) -> float:
    """How long the pendulum stayed within `success_angle` of upright once the LQR took over."""
    if record.switch_frame < 0:
        return 0.0
    theta = wrap_angle(record.true_states[record.switch_frame:, 0])
    ok = (np.abs(theta) < success_angle) & ~record.at_limit[record.switch_frame:]
    start = int(np.argmax(ok)) if ok.any() else ok.size
    bad = np.flatnonzero(~ok[start:])
    end = start + (int(bad[0]) if bad.size else ok.size - start)
    return (end - start) * FRAME_DT


def went_over_the_top(record: TrialRecord, capture_angle: float) -> bool:
    """Whether the pendulum passed upright by more than the capture angle (too much energy)."""
    theta = record.true_states[:, 0]
    return bool(np.any(theta > capture_angle) or np.any(theta < -2 * np.pi - capture_angle))


def evaluate_trial(record: TrialRecord, plan: Plan, settings: EvaluationSettings) -> Evaluation:
    """Stage `evaluate`: success, outcome, highest point, Eq. 6 cost, transition deviation.

    A pendulum that went all the way round before being caught is an overshoot, not a success.
    """
    balanced = balanced_seconds(record, settings.success_angle)
    before_switch = record.switch_frame if record.switch_frame >= 0 else None
    looped = went_over_the_top(replace(record, true_states=record.true_states[:before_switch]),
                               settings.capture_angle)
    success = balanced >= settings.hold_s - 1e-9 and not looped
    if success:
        outcome = "success"
    elif record.at_limit.any():
        outcome = "workspace_hit"
    elif record.switch_frame >= 0 and not looped:
        outcome = "caught_then_lost"
    elif went_over_the_top(record, settings.capture_angle):
        outcome = "overshoot"
    else:
        outcome = "undershoot"
    n = plan.target.states.shape[0] - 1
    executed = record.true_states[: n + 1]
    cost = settings.reward.cost(executed, record.commanded[:n], plan.target.states)
    return Evaluation(
        success=bool(success), outcome=outcome,
        max_height=float(np.max(height_fraction(record.true_states[:, 0]))),
        cost=float(cost),
        transition_deviation=float(abs(executed[-1, 0] - plan.states[-1, 0])),
        balanced_s=float(balanced),
    )


def excess_energy_at_switch(record: TrialRecord, pendulum_length: float) -> float:
    """The pendulum's energy per unit inertia at the balance controller's takeover above what
    brings it to rest upright, (theta_dot^2 / 2 - g/l (1 - cos theta)) for the idealised
    pendulum of length `pendulum_length` (§3, the estimator's). > 0: it would pass upright."""
    theta, theta_dot = record.true_states[record.switch_frame, :2]
    upright = (1.0 - np.cos(wrap_angle(float(theta)))) * GRAVITY / pendulum_length
    return 0.5 * float(theta_dot) ** 2 - upright


def energy_direction(record: TrialRecord, evaluation: Evaluation, capture_angle: float,
                     pendulum_length: float | None = None) -> float:
    """+1 if the trial had too little energy (undershoot), -1 if too much (overshoot).

    Only the motion before the hand first touched its workspace limit counts: after that the
    pendulum falls uncontrolled, and whether the fall goes over the top depends on differences
    far below anything the learner sets (measured: two plans 1e-11 apart, the same until 0.06 s
    after the hit, 1 rad apart 2 s later, one of them over the top). When the balance
    controller took over and lost the pendulum without it going over the top, and
    `pendulum_length` is given, the energy at the takeover says which way
    (`excess_energy_at_switch`): a catch of a pendulum arriving too fast runs the hand into the
    limit as surely as one arriving too slow, and counting it as short of energy sent the search
    the wrong way (drawn plants, robustness study).
    """
    if evaluation.outcome == "overshoot":
        return -1.0
    hits = np.flatnonzero(record.at_limit)
    first_hit = int(hits[0]) if hits.size else record.t.size
    controlled = replace(record, true_states=record.true_states[:first_hit])
    if went_over_the_top(controlled, capture_angle):
        return -1.0
    took_over = 0 <= record.switch_frame < first_hit
    if pendulum_length is not None and took_over and not evaluation.success:
        return -1.0 if excess_energy_at_switch(record, pendulum_length) > 0 else 1.0
    return 1.0


def plan_change(plan: Plan, previous_accel: list[float] | None) -> float | None:
    """Relative RMS change of the planned hand acceleration from the previous planned trial."""
    if previous_accel is None or plan.kind != "planned":
        return None
    previous = np.asarray(previous_accel, dtype=float)
    if previous.shape != plan.accel.shape:
        return None
    scale = max(float(np.sqrt(np.mean(previous**2))), 1e-9)
    return float(np.sqrt(np.mean((plan.accel - previous) ** 2)) / scale)


def stall_reasons(history: list[dict], settings: AdjustSettings) -> list[str]:
    """Why model-based learning stopped making progress between the last two planned trials.

    "no_rise": the highest point did not rise by `min_height_gain`; "model_frozen": no model
    parameter changed by more than `min_parameter_change` relative (the paper's Table 1,
    trials 3 and 4); "plan_frozen": the planned hand motion changed by less than
    `min_plan_change` (its nonparametric runs). Empty if learning is still progressing.
    """
    planned = [h for h in history if h["kind"] == "planned"]
    if len(planned) < 2:
        return []
    before, last = planned[-2], planned[-1]
    reasons = []
    if last["max_height"] - before["max_height"] < settings.min_height_gain:
        reasons.append("no_rise")
    changes = [abs(last[k] - before[k]) / max(abs(before[k]), 1e-9) for k in ("alpha1", "alpha2")
               if last.get(k) is not None and before.get(k) is not None]
    if changes and max(changes) < settings.min_parameter_change:
        reasons.append("model_frozen")
    if last.get("plan_change") is not None and last["plan_change"] < settings.min_plan_change:
        reasons.append("plan_frozen")
    return reasons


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
