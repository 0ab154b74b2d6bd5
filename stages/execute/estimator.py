"""State estimation from delayed vision (§3): a Kalman filter that predicts over the delay.

Vision reports (theta, x) at 60 Hz, each about `delay` old. A Kalman filter with an idealised
pendulum model, fixed during learning as in the paper, tracks the state at the measurement
time; the estimate is then predicted forward over the delay with the hand accelerations
already made, so the controller acts on the present state. Beyond the paper, the model's
pendulum may lose energy as the robot's does, by viscous damping and dry friction (fitted to
the trials, `stages.fit.fit_losses`): a model without them decelerates the pendulum too
little, in the filter and over the delay, and its velocity estimate reads high.

The filter is written for this 4-state problem, in plain floats: the hand (x, x_dot) moves
with the known hand acceleration whatever the pendulum does, and the pendulum's idealised
dynamics depend on the hand only through that acceleration, so with block-diagonal process
and measurement noise the covariance stays block-diagonal and the filter is exactly two
2-state filters: an extended Kalman filter for (theta, theta_dot) and a linear one for
(x, x_dot). A generic filter on numpy arrays (filterpy's) would cost many times a trial's
physics; filterpy still gives the process noise (`Q_discrete_white_noise`).
"""

from __future__ import annotations

import math

import numpy as np
from filterpy.common import Q_discrete_white_noise

from stages.execute.pendulum_model import (
    FILTER_SUBSTEPS,
    PREDICTION_SUBSTEPS,
    CommandHistory,
    integrate,
)
from stages.vocabulary import FRAME_DT

Covariance2 = tuple[float, float, float]  # (p00, p01, p11) of a symmetric 2x2 covariance


def _propagated(cov: Covariance2, f: tuple[float, float, float, float],
                noise: Covariance2) -> Covariance2:
    """F P F^T + Q for one 2-state block, F = [[a, b], [c, d]]."""
    p00, p01, p11 = cov
    a, b, c, d = f
    r00, r01 = a * p00 + b * p01, a * p01 + b * p11  # first row of F P
    r10, r11 = c * p00 + d * p01, c * p01 + d * p11  # second row
    return (r00 * a + r01 * b + noise[0], r00 * c + r01 * d + noise[1],
            r10 * c + r11 * d + noise[2])


def _corrected(position: float, velocity: float, cov: Covariance2, variance: float,
               measured: float) -> tuple[float, float, Covariance2]:
    """The Kalman measurement update of one 2-state block whose first state is measured."""
    p00, p01, p11 = cov
    s = p00 + variance
    k0, k1 = p00 / s, p01 / s
    innovation = measured - position
    return (position + k0 * innovation, velocity + k1 * innovation,
            (p00 - k0 * p00, p01 - k0 * p01, p11 - k1 * p01))


class DelayedVisionEstimator:
    """Kalman filter on delayed (theta, x) measurements with forward prediction over the delay.

    Its model is the idealised pendulum of `length`, its velocity decaying at `damping` (1/s)
    and braked by dry `friction` (rad/s^2; both 0 for the paper's). The pendulum's covariance
    is (p_tt, p_td, p_dd) over (theta, theta_dot), the hand's (q_xx, q_xv, q_vv) over
    (x, x_dot): the two blocks of the 4x4 covariance (see the module).
    """

    def __init__(self, start: np.ndarray, length: float, delay: float, angle_noise: float,
                 position_noise: float, angular_accel_noise: float, accel_noise: float,
                 commands: CommandHistory, predict_forward: bool = True,
                 damping: float = 0.0, friction: float = 0.0) -> None:
        """Start from a known state (the pendulum hanging at rest before the trial)."""
        self.length, self.delay, self.commands = length, delay, commands
        self.damping, self.friction = damping, friction
        self.predict_forward = predict_forward
        self.state = tuple(float(v) for v in start)
        self.pendulum_cov = (1e-4, 0.0, 1e-3)
        self.hand_cov = (1e-6, 0.0, 1e-5)
        q_pendulum = Q_discrete_white_noise(2, dt=FRAME_DT, var=angular_accel_noise**2)
        q_hand = Q_discrete_white_noise(2, dt=FRAME_DT, var=accel_noise**2)
        # Plain floats: numpy scalars would make every substep's arithmetic numpy's (slower).
        self.pendulum_noise = (float(q_pendulum[0, 0]), float(q_pendulum[0, 1]),
                               float(q_pendulum[1, 1]))
        self.hand_noise = (float(q_hand[0, 0]), float(q_hand[0, 1]), float(q_hand[1, 1]))
        self.angle_var = max(angle_noise, 1e-4) ** 2
        self.position_var = max(position_noise, 1e-5) ** 2
        self.filter_time = -delay  # the filter's state is at this time (the latest measurement)

    @property
    def x(self) -> np.ndarray:
        """The filter's state (theta, theta_dot, x, x_dot) at `filter_time`."""
        return np.array(self.state)

    @property
    def P(self) -> np.ndarray:  # noqa: N802 (the usual name of a Kalman covariance)
        """The filter's 4x4 covariance at `filter_time` (block-diagonal)."""
        (ptt, ptd, pdd), (qxx, qxv, qvv) = self.pendulum_cov, self.hand_cov
        return np.array([[ptt, ptd, 0, 0], [ptd, pdd, 0, 0], [0, 0, qxx, qxv], [0, 0, qxv, qvv]])

    def predict(self, dt: float) -> None:
        """Time update over dt: the state by the filter's model, P <- F P F^T + Q per block."""
        self.state, pendulum_f = integrate(self.state, self.filter_time,
                                            self.filter_time + dt, self.length, self.commands,
                                            FILTER_SUBSTEPS, jacobian=True,
                                            damping=self.damping, friction=self.friction)
        self.pendulum_cov = _propagated(self.pendulum_cov, pendulum_f, self.pendulum_noise)
        self.hand_cov = _propagated(self.hand_cov, (1.0, dt, 0.0, 1.0), self.hand_noise)

    def update(self, measured_at: float, measurement: tuple[float, float] | np.ndarray) -> None:
        """Fold in one vision measurement (theta, x) taken at `measured_at`."""
        dt = measured_at - self.filter_time
        if dt > 0:
            self.predict(dt)
        theta, theta_dot, x, x_dot = self.state
        angle, position = float(measurement[0]), float(measurement[1])
        # Angles are unwrapped: take the measurement branch nearest the prediction.
        angle += 2 * math.pi * round((theta - angle) / (2 * math.pi))
        theta, theta_dot, self.pendulum_cov = _corrected(theta, theta_dot, self.pendulum_cov,
                                                         self.angle_var, angle)
        x, x_dot, self.hand_cov = _corrected(x, x_dot, self.hand_cov, self.position_var,
                                             position)
        self.state = (theta, theta_dot, x, x_dot)
        self.filter_time = measured_at

    def estimate(self, now: float) -> np.ndarray:
        """The state at `now`: predicted forward over the delay, or the delayed estimate."""
        if not self.predict_forward:
            return np.array(self.state)
        moved, _ = integrate(self.state, self.filter_time, now, self.length, self.commands,
                              PREDICTION_SUBSTEPS, damping=self.damping, friction=self.friction)
        return np.array(moved)
