"""Stage `evaluate`: judge a trial and decide the next task-level adjustment (§6.2, §6.3).

Success is the pendulum staying near upright for several seconds with the hand inside the
workspace. When model-based learning stops making progress (the highest point stops rising,
or the model parameters stop changing, as in the paper's Table 1), direct task-level learning
searches a task parameter: the shift of the desired angle at the planned transition, by binary
search from 0.5 rad with an initial step of 0.2 rad, its direction set by undershoot vs overshoot.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from pipeline.task import Eq6Weights, height_fraction, wrap_angle
from pipeline.vocabulary import FRAME_DT, Evaluation, LearnerState, Plan, TaskModel, TrialRecord


@dataclass(frozen=True)
class EvaluationSettings:
    """Success criterion and Eq. 6 weights for the reported cost."""

    hold_s: float
    success_angle: float
    capture_angle: float
    reward: Eq6Weights


@dataclass(frozen=True)
class AdjustSettings:
    """The direct task-level learning strategy (conf/adjust)."""

    strategy: str
    initial: float
    step: float
    min_height_gain: float
    min_parameter_change: float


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


def energy_direction(record: TrialRecord, evaluation: Evaluation, capture_angle: float) -> float:
    """+1 if the trial had too little energy (undershoot), -1 if too much (overshoot)."""
    if evaluation.outcome == "overshoot" or went_over_the_top(record, capture_angle):
        return -1.0
    return 1.0


def stalled(history: list[dict], settings: AdjustSettings) -> bool:
    """Model-based learning stopped making progress between the last two planned trials.

    Either the highest point did not rise by `min_height_gain`, or no model parameter changed
    by more than `min_parameter_change` relative (the paper's Table 1, trials 3 and 4).
    """
    planned = [h for h in history if h["kind"] == "planned"]
    if len(planned) < 2:
        return False
    before, last = planned[-2], planned[-1]
    no_rise = last["max_height"] - before["max_height"] < settings.min_height_gain
    changes = [abs(last[k] - before[k]) / max(abs(before[k]), 1e-9) for k in ("alpha1", "alpha2")
               if last.get(k) is not None and before.get(k) is not None]
    frozen = bool(changes) and max(changes) < settings.min_parameter_change
    return no_rise or frozen


def next_learner_state(
    state: LearnerState,
    trial: int,
    kind: str,
    model: TaskModel,
    record: TrialRecord,
    evaluation: Evaluation,
    adjust: AdjustSettings,
    capture_angle: float,
) -> LearnerState:
    """What the next trial starts from: history, and the next Δθ of the binary search (§6.3)."""
    entry = {
        "trial": trial, "kind": kind, "success": evaluation.success,
        "outcome": evaluation.outcome, "max_height": evaluation.max_height,
        "alpha1": model.alpha1, "alpha2": model.alpha2,
        "delta_theta": state.delta_theta, "c": state.c, "stalled": False,
    }
    history = [*state.history, entry]
    if evaluation.success:
        return replace(state, succeeded=True, history=history)
    if adjust.strategy == "none" or kind != "planned":
        return replace(state, history=history)
    direction = energy_direction(record, evaluation, capture_angle)
    if not state.adjusting:
        if not stalled(history, adjust):
            return replace(state, history=history)
        entry["stalled"] = True
        low, high = (state.delta_theta, None) if direction > 0 else (None, state.delta_theta)
        return replace(state, adjusting=True, delta_theta=direction * adjust.initial,
                       step=adjust.step, low=low, high=high, history=history)
    low, high = state.low, state.high
    if direction > 0:
        low = state.delta_theta if low is None else max(low, state.delta_theta)
    else:
        high = state.delta_theta if high is None else min(high, state.delta_theta)
    if low is not None and high is not None:
        value, step = 0.5 * (low + high), 0.5 * (high - low)
    else:
        value, step = state.delta_theta + direction * state.step, state.step
    return replace(state, delta_theta=float(value), step=float(step), low=low, high=high,
                   history=history)
