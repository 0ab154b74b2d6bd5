"""The estimator's pendulum losses (§3, beyond the paper): damping and dry friction fitted to
the robot's trials, so that the Kalman filter's model decelerates the pendulum as it does."""

from __future__ import annotations

import numpy as np
from scipy.optimize import lsq_linear

from stages.fit.parametric import window_sums
from stages.vocabulary import FRAME_DT, PendulumLosses


def fit_losses(rows: np.ndarray, angle_at: str, window: int) -> PendulumLosses:
    """Eq. 1 with a dry-friction term fitted to the rows by least squares on `window`-frame
    sums (`window_sums`), its losses kept non-negative:

        theta_dot[k+1] = (1 - a1) theta_dot[k] + a2 f[k] - phi dt sign(theta_dot[k]),

    damping a1 / dt and friction phi. Eq. 1's a1 alone absorbs the friction into a damping that
    is right at one speed only. The friction's share of a frame's velocity change is a few
    hundredths of a rad/s, below the smoothed velocities' noise: long windows and the free
    swing after a trial (the pendulum slowing down with the hand at rest) tell it apart.
    No rows, or too few whole windows: no losses (the idealised pendulum).
    """
    features, targets = window_sums(rows, angle_at, window, friction=True)
    if len(targets) < 3:
        return PendulumLosses(0.0, 0.0)
    # a1 and phi >= 0 (a pendulum that gains energy is no fit); a2 free (the filter's
    # length is calibrated apart).
    fitted = lsq_linear(features, targets, bounds=([0.0, -np.inf, 0.0], np.inf)).x
    return PendulumLosses(damping_per_s=float(fitted[0]) / FRAME_DT,
                          friction_rad_s2=float(fitted[2]))
