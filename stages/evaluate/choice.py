"""adjust=auto: which task parameter explains a failed trial's deviation from its plan (§7).

"The task parameters to adjust can be found automatically by comparing the planned and actual
trajectories." The executed trajectory X missed the plan P by D = X - P. The learned model,
driven by the hand accelerations the arm really made, gives R: the part H = R - P of the
deviation is the arm's following error (the plan asked the hand for what it did not do), the
rest, M = X - R, the model's error about the pendulum. After the failed trial the plan is made
again on the same learned model with each candidate task parameter moved the way its search
would move it; the change S of the planned trajectory is the candidate's effect through the
plan and the model, and the change of the plan's hand demand (RMS acceleration, ratio r) its
effect on the following error, which grows with how hard the hand is driven. The candidate's
predicted effect on the executed trajectory is E = S + (r - 1) H, and its score the cosine
between E and the correction -D, in the metric of the planner's own cost (Eq. 6: the state
weights on every frame, the transition weights on the last) on the plan's phase (the fraction
of the swing-up done, so that c, which changes the horizon, compares with the others): 1
means a multiple of the move cancels the deviation, which the binary search then finds. The
search runs on the candidate that scores highest.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from stages.evaluate.adjust import AdjustSettings, ParameterChoice
from stages.plan.predictors import theta_dot_model
from stages.plan.rollout import rollout
from stages.task import Eq6Weights
from stages.vocabulary import Plan, TaskModel, TrialRecord, task_parameters

# A plan of the failed trial's model for the given task parameters (the plan stage's).
Replan = Callable[[dict[str, float]], Plan]


def on_phase(states: np.ndarray, points: int) -> np.ndarray:
    """`states` (frames 0..N) resampled at `points` equally spaced fractions of the swing-up."""
    n = states.shape[0] - 1
    phase, grid = np.arange(n + 1) / n, np.linspace(0.0, 1.0, points)
    return np.column_stack([np.interp(grid, phase, states[:, j]) for j in range(states.shape[1])])


def cost_weights(reward: Eq6Weights, points: int) -> np.ndarray:
    """Eq. 6's weight of each state variable at each of `points` phases (start excluded)."""
    weights = np.tile(reward.state, (points, 1))
    weights[0] = 0.0  # every plan starts where the pendulum hangs
    weights[-1] += reward.transition
    return weights


def explained(correction: np.ndarray, effects: dict[str, np.ndarray],
              weights: np.ndarray) -> dict[str, float]:
    """Per candidate, the cosine between its effect and the correction in the weighted metric.

    1: moving the candidate changes the trajectory exactly as the correction asks (a multiple
    of it cancels the deviation); 0: its effect is orthogonal to it; negative: the move makes
    it worse. A candidate without effect scores 0.
    """
    size = float(np.sqrt(np.sum(weights * correction**2)))
    scores = {}
    for name, effect in effects.items():
        norm = float(np.sqrt(np.sum(weights * effect**2)))
        scores[name] = (float(np.sum(weights * effect * correction)) / (norm * size)
                        if norm > 0 and size > 0 else 0.0)
    return scores


def hand_demand(accel: np.ndarray) -> float:
    """How hard a plan drives the hand: the RMS of its accelerations."""
    return float(np.sqrt(np.mean(accel**2)))


def choose_parameter(replan: Replan, plan: Plan, record: TrialRecord, model: TaskModel,
                     rows: np.ndarray | None, adjust: AdjustSettings, reward: Eq6Weights,
                     direction: float) -> ParameterChoice:
    """The candidate whose predicted effect on the execution best cancels its deviation.

    Each candidate is moved by its search's first value, `direction` times its `initial`
    (+ more energy), from where the trial's target had it; `model` and `rows` are the learned
    model the plan was made on.
    """
    n = plan.states.shape[0] - 1
    executed = record.true_states[: n + 1]
    driven = rollout(theta_dot_model(model, rows), plan.states[0], record.hand_accel[:n]).states
    following = driven - plan.states  # H: what the arm's following error did, per the model
    correction = plan.states - executed  # -D
    weights = cost_weights(reward, n + 1)
    size = {name: float(np.sqrt(np.sum(weights * part**2)))
            for name, part in (("following", following), ("model", executed - driven))}
    current = task_parameters(plan.target)
    effects, details = {}, {}
    for name, search in adjust.candidates.items():
        moved = replan({**current, name: current[name] + direction * search.initial})
        shift = on_phase(moved.states, n + 1) - plan.states  # S
        ratio = hand_demand(moved.accel) / max(hand_demand(plan.accel), 1e-9)  # r
        effects[name] = shift + (ratio - 1.0) * following
        details[name] = {"probe": direction * search.initial,
                         "plan_score": explained(correction, {name: shift}, weights)[name],
                         "demand_ratio": ratio, "transition_theta": float(shift[-1, 0]),
                         "transition_theta_dot": float(shift[-1, 1])}
    scores = explained(correction, effects, weights)
    for name in details:
        details[name].update(following_error=size["following"], model_error=size["model"])
    chosen = max(scores, key=lambda name: scores[name])
    return ParameterChoice(parameter=chosen, scores=scores, details=details)
