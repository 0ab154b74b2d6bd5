"""Stage `fit`'s task model: the configured kind, parametric (Eq. 1) or nonparametric (§4)."""

from __future__ import annotations

import numpy as np

from stages.fit.nonparametric import LocalModelSettings, fit_nonparametric
from stages.fit.parametric import fit_parametric
from stages.vocabulary import TaskModel


def fit_task_model(kind: str, rows: np.ndarray, angle_at: str = "mid_frame", window: int = 6,
                   local: LocalModelSettings | None = None) -> TaskModel:
    """Stage `fit`: the task model of the configured kind from all training rows so far."""
    if len(rows) == 0:
        return TaskModel(kind=kind, alpha1=None, alpha2=None, n_frames=0, angle_at=angle_at)
    if kind == "parametric":
        return fit_parametric(rows, angle_at, window)
    if kind == "nonparametric" and local is not None:
        return fit_nonparametric(rows, local, angle_at)
    raise ValueError(f"unknown model kind {kind!r}")
