"""The planner's data-support term: keep the plan where the nonparametric model has data (§7)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stages.plan.rollout import Rollout


@dataclass(frozen=True)
class DataSupport:
    """The planner's data-support term (§7's open question; conf/planner `support`).

    The support S of a model query is its total kernel weight relative to the median over
    the stored points themselves (1: as much data around it as around a typical stored
    point). Each planned frame with S below `min_relative` pays
    `weight * log(min_relative / S)^2`, which keeps the plan where the nonparametric model
    has data. `weight` 0 turns it off.
    """

    weight: float
    min_relative: float


def support_residuals(run: Rollout, support: DataSupport) -> tuple[np.ndarray, np.ndarray]:
    """The data-support term's residuals sqrt(weight) log(min_relative / S) where S is short.

    A floor of 1e-3 min_relative on S bounds the penalty of a query with no data at all.
    """
    n_params = run.sensitivities.shape[2] if run.sensitivities is not None else 0
    if support.weight <= 0 or run.support is None:
        return np.empty(0), np.empty((0, n_params))
    floor = 1e-3 * support.min_relative
    s = np.maximum(run.support, floor)
    short = run.support < support.min_relative
    scale = np.sqrt(support.weight)
    residuals = scale * np.where(short, np.log(support.min_relative / s), 0.0)
    active = short & (run.support > floor)
    jacobian = -scale * (active / s)[:, None] * run.support_jacobian
    return residuals, jacobian
