"""The stall rule: when model-based learning stops making progress (§6.3, Table 1)."""

from __future__ import annotations

import numpy as np

from stages.evaluate.adjust import AdjustSettings
from stages.vocabulary import Plan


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
