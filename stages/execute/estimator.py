"""State estimation from delayed vision (§3): a Kalman filter that predicts over the delay.

Vision reports (theta, x) at 60 Hz, each about `delay` old. An unscented Kalman filter
(filterpy) with an idealised pendulum model, fixed during learning as in the paper, tracks the
state at the measurement time; the estimate is then predicted forward over the delay with the
hand accelerations already commanded, so the controller acts on the present state.
"""

from __future__ import annotations

import numpy as np
from filterpy.common import Q_discrete_white_noise
from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter
from scipy.linalg import block_diag

from pipeline.vocabulary import FRAME_DT, GRAVITY

SUBSTEPS_PER_FRAME = 5  # 1/300 s: aligns with frame boundaries and with a 0.12 s delay


class CommandHistory:
    """Hand accelerations sent so far, one per frame; zero before the first and after the last."""

    def __init__(self, n_frames: int) -> None:
        """Room for `n_frames` commands."""
        self.values = np.zeros(n_frames + 1)

    def at(self, t: float) -> float:
        """The command acting at time t (piecewise constant over frames)."""
        frame = int(np.floor(t / FRAME_DT + 1e-9))
        return float(self.values[frame]) if 0 <= frame < self.values.size else 0.0


def ideal_propagate(state: np.ndarray, t0: float, t1: float, length: float,
                    commands: CommandHistory) -> np.ndarray:
    """Integrate the idealised pendulum on the commanded hand from t0 to t1 (symplectic Euler)."""
    n = max(0, int(round((t1 - t0) / FRAME_DT * SUBSTEPS_PER_FRAME)))
    h = FRAME_DT / SUBSTEPS_PER_FRAME
    theta, theta_dot, x, x_dot = state
    for i in range(n):
        u = commands.at(t0 + (i + 0.5) * h)
        theta_dot += h * (GRAVITY * np.sin(theta) + u * np.cos(theta)) / length
        theta += h * theta_dot
        x += h * x_dot + 0.5 * h * h * u
        x_dot += h * u
    return np.array([theta, theta_dot, x, x_dot])


class DelayedVisionEstimator:
    """UKF on delayed (theta, x) measurements with forward prediction over the delay."""

    def __init__(self, start: np.ndarray, length: float, delay: float, angle_noise: float,
                 position_noise: float, angular_accel_noise: float, accel_noise: float,
                 commands: CommandHistory, predict_forward: bool = True) -> None:
        """Start from a known state (the pendulum hanging at rest before the trial)."""
        self.length, self.delay, self.commands = length, delay, commands
        self.predict_forward = predict_forward
        points = MerweScaledSigmaPoints(4, alpha=0.3, beta=2.0, kappa=0.0)
        self.ukf = UnscentedKalmanFilter(
            dim_x=4, dim_z=2, dt=FRAME_DT, hx=lambda s: s[[0, 2]],
            fx=lambda s, dt, t0: ideal_propagate(s, t0, t0 + dt, length, commands),
            points=points,
        )
        self.ukf.x = np.asarray(start, dtype=float).copy()
        self.ukf.P = np.diag([1e-4, 1e-3, 1e-6, 1e-5])
        self.ukf.Q = block_diag(
            Q_discrete_white_noise(2, dt=FRAME_DT, var=angular_accel_noise**2),
            Q_discrete_white_noise(2, dt=FRAME_DT, var=accel_noise**2),
        )
        self.ukf.R = np.diag([max(angle_noise, 1e-4) ** 2, max(position_noise, 1e-5) ** 2])
        self.filter_time = -delay  # the filter's state is at this time (the latest measurement)

    def update(self, measured_at: float, measurement: np.ndarray) -> None:
        """Fold in one vision measurement taken at `measured_at`."""
        dt = measured_at - self.filter_time
        if dt > 0:
            self.ukf.predict(dt=dt, t0=self.filter_time)
        # Angles are unwrapped: take the measurement branch nearest the prediction.
        z = np.array(measurement, dtype=float)
        z[0] += 2 * np.pi * np.round((self.ukf.x[0] - z[0]) / (2 * np.pi))
        self.ukf.update(z)
        self.filter_time = measured_at

    def estimate(self, now: float) -> np.ndarray:
        """The state at `now`: predicted forward over the delay, or the delayed estimate."""
        if not self.predict_forward:
            return self.ukf.x.copy()
        return ideal_propagate(self.ukf.x, self.filter_time, now, self.length, self.commands)
