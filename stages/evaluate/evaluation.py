"""Stage `evaluate`: judge a trial, success, outcome, highest point and Eq. 6 cost (§6.2)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from stages.task import Eq6Weights, height_fraction, wrap_angle
from stages.vocabulary import FRAME_DT, Evaluation, Plan, TrialRecord


@dataclass(frozen=True)
class EvaluationSettings:
    """Success criterion and Eq. 6 weights for the reported cost."""

    hold_s: float
    success_angle: float
    capture_angle: float
    reward: Eq6Weights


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


def balanced_at_end(record: TrialRecord, success_angle: float, window_s: float = 1.0) -> bool:
    """Whether the balance controller took over, the pendulum never fell after that (always
    within a quarter turn of upright: a loop caught again is no balance) and over the trial's
    last `window_s` it stayed within `success_angle` of upright with the hand off the
    workspace limit (a kick may take it out of that band for a while)."""
    if record.switch_frame < 0:
        return False
    theta = np.abs(wrap_angle(record.true_states[record.switch_frame:, 0]))
    last = max(0, theta.size - int(round(window_s / FRAME_DT)))
    return bool(theta.max() < np.pi / 2 and np.all(theta[last:] < success_angle)
                and not record.at_limit[record.switch_frame + last:].any())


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
