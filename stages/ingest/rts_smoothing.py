"""Velocities from noisy positions by a Rauch-Tung-Striebel smoother with a white-jerk prior.

A smoothing spline (`stages.ingest.smoothing`) penalises the second derivative, so it shrinks
the accelerations towards zero, and with them the one-step velocity changes a task model is
fitted to: the model then underrates what the hand does to the pendulum and its plans
overshoot. This smoother's prior penalises the jerk instead (a triple integrator driven by
white noise, the state-space form of a quintic smoothing spline), so an acceleration is kept
as the data show it. filterpy runs the Kalman filter and the RTS pass.
"""

from __future__ import annotations

import numpy as np
from filterpy.common import Q_discrete_white_noise
from filterpy.kalman import KalmanFilter
from scipy.interpolate import CubicHermiteSpline

# The prior's spread of the first estimate's velocity and acceleration: wide, so that the
# first measurements decide them.
INITIAL_VELOCITY_SD = 10.0
INITIAL_ACCELERATION_SD = 100.0


def white_jerk_path(t: np.ndarray, y: np.ndarray, jerk_psd: float, noise_sd: float
                    ) -> np.ndarray:
    """Smoothed (position, velocity, acceleration) at the sample times t, shape (n, 3).

    `jerk_psd` is the prior's white-jerk spectral density (units of y squared per s^5): the
    larger, the less smoothing. `noise_sd` is the measurements' standard deviation.
    """
    steps = np.diff(t)
    kf = KalmanFilter(dim_x=3, dim_z=1)
    kf.H = np.array([[1.0, 0.0, 0.0]])
    kf.R = np.array([[noise_sd**2]])
    kf.x = np.array([y[0], 0.0, 0.0])
    kf.P = np.diag([noise_sd**2, INITIAL_VELOCITY_SD**2, INITIAL_ACCELERATION_SD**2])
    # The first measurement updates the prior without a prediction: a zero step.
    transitions = [_transition(h) for h in np.r_[0.0, steps]]
    noises = [Q_discrete_white_noise(3, dt=h, var=jerk_psd) if h > 0 else np.zeros((3, 3))
              for h in np.r_[0.0, steps]]
    means, covariances, _, _ = kf.batch_filter(y[:, None], Fs=transitions, Qs=noises)
    smoothed, _, _, _ = kf.rts_smoother(means, covariances, Fs=transitions, Qs=noises)
    return smoothed


def _transition(h: float) -> np.ndarray:
    """The triple integrator's transition over a step of h seconds."""
    return np.array([[1.0, h, 0.5 * h * h], [0.0, 1.0, h], [0.0, 0.0, 1.0]])


def smooth_white_jerk(t: np.ndarray, theta: np.ndarray, x: np.ndarray, at: np.ndarray,
                      jerk_psd: tuple[float, float], noise_sd: tuple[float, float]
                      ) -> np.ndarray:
    """States (theta, theta_dot, x, x_dot) at the times `at`, from noisy (theta, x) at t.

    Between samples the smoothed paths are joined by cubic Hermite pieces (position with its
    velocity, velocity with its acceleration), so states at frame times that fall between the
    camera's samples keep the smoother's derivatives.
    """
    columns = []
    for signal, psd, sd in zip((theta, x), jerk_psd, noise_sd, strict=True):
        path = white_jerk_path(t, signal, psd, sd)
        columns += [CubicHermiteSpline(t, path[:, 0], path[:, 1])(at),
                    CubicHermiteSpline(t, path[:, 1], path[:, 2])(at)]
    return np.stack(columns, axis=1)
