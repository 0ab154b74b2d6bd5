"""Velocities and the hand acceleration from noisy positions, by smoothing splines."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import make_smoothing_spline


def smooth(
    t: np.ndarray,
    theta: np.ndarray,
    x: np.ndarray,
    at: np.ndarray | None = None,
    lam: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """States (theta, theta_dot, x, x_dot) and hand acceleration from noisy positions.

    Smoothing splines (scipy), evaluated at `at` (default: the sample times). `lam` is the
    smoothing penalty, the same for both signals; None chooses it per signal by generalised
    cross-validation.
    """
    at = t if at is None else at
    theta_spline = make_smoothing_spline(t, theta, lam=lam)
    x_spline = make_smoothing_spline(t, x, lam=lam)
    states = np.stack(
        [theta_spline(at), theta_spline.derivative()(at), x_spline(at), x_spline.derivative()(at)],
        axis=1,
    )
    return states, x_spline.derivative(2)(at)
