"""A demonstration with another pendulum, Froude-rescaled to the robot's (§7)."""

from __future__ import annotations

import numpy as np

from stages.ingest.smoothing import smooth
from stages.vocabulary import FRAME_DT


def froude_rescaled(t: np.ndarray, theta: np.ndarray, x: np.ndarray, length_ratio: float,
                    lam: float | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Times, states and hand accelerations of a swing-up moved to a longer or shorter pendulum.

    The pendulum is `length_ratio` times as long (§7: a demonstration with another
    pendulum), and the result is sampled at 60 Hz.

    Froude scaling keeps Eq. 1's dynamics, theta_ddot = (g sin theta + x_ddot cos theta) / l,
    unchanged for l -> r l: time stretches by sqrt(r), hand positions by r, angles stay, so
    angular velocities divide by sqrt(r), hand velocities multiply by sqrt(r) and hand
    accelerations stay. The smoothing splines (penalty `lam`) are fitted on the demonstration's
    own clock and read at the robot's frames.
    """
    stretch = float(np.sqrt(length_ratio))
    frames = int(np.floor(t[-1] * stretch / FRAME_DT + 1e-9)) + 1
    robot_t = np.arange(frames) * FRAME_DT
    states, accel = smooth(t, theta, x, at=robot_t / stretch, lam=lam)
    states *= [1.0, 1.0 / stretch, length_ratio, stretch]
    return robot_t, states, accel
