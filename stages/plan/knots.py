"""The spline knot basis of the planned hand acceleration, and the demonstration as knots (§6.1)."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import make_interp_spline

from stages.vocabulary import FRAME_DT, Target


def knot_basis(n_frames: int, spacing: int) -> tuple[np.ndarray, np.ndarray]:
    """Knot frames and the (n_frames, n_knots) matrix mapping knot values to accelerations."""
    knots = np.unique(np.r_[np.arange(0, n_frames, spacing), n_frames - 1])
    if knots.size < 4:
        knots = np.unique(np.linspace(0, n_frames - 1, min(4, n_frames)).round().astype(int))
    degree = min(3, knots.size - 1)
    basis = make_interp_spline(knots * FRAME_DT, np.eye(knots.size), k=degree)(
        np.arange(n_frames) * FRAME_DT
    )
    return knots, basis


def target_knots(target: Target, spacing: int) -> tuple[np.ndarray, np.ndarray]:
    """The knot basis over the target's horizon and the target's hand motion as knots (§6.1).

    The knots are the least-squares fit of the spline to the demonstrated (adjusted)
    accelerations: the seed the planner refines.
    """
    _, basis = knot_basis(target.states.shape[0] - 1, spacing)
    return basis, np.linalg.lstsq(basis, target.accel, rcond=None)[0]
