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

from stages.vocabulary import FRAME_DT, GRAVITY

# The model's integration steps, each aligned with frame boundaries and with a 0.12 s delay.
# Between measurements 1/600 s: at 1/300 s the filter read theta_dot a further 0.02 rad/s low
# over the swing; over the delay 1/300 s, where the 36 substeps a frame are most of the
# filter's time (docs/models.md, "The estimator's bias").
FILTER_SUBSTEPS = 10
PREDICTION_SUBSTEPS = 5


class CommandHistory:
    """Hand accelerations so far, per frame: one, or two where the camera's exposure splits the
    frame (`split`: the fraction of each frame before it; 1, no split); zero before the first
    frame and after the last."""

    def __init__(self, n_frames: int, split: float = 1.0) -> None:
        """Room for `n_frames` frames."""
        self.values = np.zeros(n_frames + 1)  # each frame's mean
        self.split = split
        # Per piece of a frame (before, after the split), for the filter's per-substep reads:
        # the acceleration u, and the pendulum's gravity and hand terms as one sine (see
        # `_integrate`), g sin(theta) + u cos(theta) = |(g, u)| sin(theta + atan2(u, g)).
        self._floats = [0.0] * (2 * n_frames + 2)
        self._norms = [GRAVITY] * (2 * n_frames + 2)
        self._phases = [0.0] * (2 * n_frames + 2)

    def set(self, frame: int, value: float, after: float | None = None) -> None:
        """Record one frame: its acceleration before the split, and `after` it (None: the same)."""
        value = float(value)
        pieces = ((value, math.hypot(GRAVITY, value), math.atan2(value, GRAVITY)),)
        if after is None:
            after, pieces = value, pieces * 2
        else:
            after = float(after)
            pieces += ((after, math.hypot(GRAVITY, after), math.atan2(after, GRAVITY)),)
        self.values[frame] = self.split * value + (1.0 - self.split) * after
        piece = 2 * frame
        (self._floats[piece], self._norms[piece], self._phases[piece]), (
            self._floats[piece + 1], self._norms[piece + 1], self._phases[piece + 1]) = pieces

    def at(self, t: float) -> float:
        """The acceleration acting at time t (piecewise constant over the frames' pieces)."""
        position = t / FRAME_DT + 1e-9
        frame = math.floor(position)
        if not 0 <= frame < self.values.size:
            return 0.0
        return self._floats[2 * frame + int(position - frame >= self.split)]


def _integrate(state: tuple[float, float, float, float], t0: float, t1: float, length: float,
               commands: CommandHistory, substeps: int, jacobian: bool = False,
               damping: float = 0.0, friction: float = 0.0):
    """The pendulum on the moving hand from t0 to t1 (symplectic Euler, `substeps` a frame): the
    idealised one, its angular velocity decaying at `damping` (1/s) and braked by dry
    `friction` (rad/s^2, against the velocity a substep starts with; at rest it chatters by
    one substep's h friction, a thousandth of a rad/s).

    Returns the state and, with `jacobian`, d (theta, theta_dot)(t1) / d (theta, theta_dot)(t0)
    as (a, b, c, d) of the 2x2 matrix [[a, b], [c, d]] (the friction's, zero but where the
    velocity crosses zero, left out). The command of each substep is that of the frame holding
    its midpoint (as `CommandHistory.at`), looked up once per frame: this loop runs some 45
    substeps per 60 Hz frame and is most of the filter's time.
    """
    n = max(0, int(round((t1 - t0) / FRAME_DT * substeps)))
    h = FRAME_DT / substeps
    theta, theta_dot, x, x_dot = state
    a, b, c, d = 1.0, 0.0, 0.0, 1.0
    if n == 0:
        return (theta, theta_dot, x, x_dot), (a, b, c, d)
    sin, cos = math.sin, math.cos
    floats, norms, phases = commands._floats, commands._norms, commands._phases
    per, frames = substeps, commands.values.size
    # How many of a frame's substeps act before its split (by their midpoints, as `at`).
    before = min(per, max(0, math.ceil(commands.split * per - 0.5)))
    first = t0 / FRAME_DT + 1e-9  # substep i acts in frame floor(first + (i + 0.5) / per)
    frame = math.floor(first + 0.5 / per)
    j = per - min(per, math.ceil(per * (frame + 1 - first) - 0.5))  # the first one's, in it
    h_l, keep, h_f = h / length, 1.0 - h * damping, h * friction
    done = 0
    while done < n:
        # One piece of a frame: substeps j up to its split, or up to its end.
        count = (before if j < before else per) - j
        if count > n - done:
            count = n - done
        # Gravity and hand in one sine: h (g sin(theta) + u cos(theta)) / l = r sin(theta + phase).
        if 0 <= frame < frames:
            piece = 2 * frame + (j >= before)
            u, r, phase = floats[piece], h_l * norms[piece], phases[piece]
        else:
            u, r, phase = 0.0, h_l * GRAVITY, 0.0
        if jacobian:
            for _ in range(count):
                turned = theta + phase
                # One step: theta_dot' = keep theta_dot + h k, theta' = theta + h theta_dot',
                # with h k' = slope; its matrix [[1 + h slope, h keep], [slope, keep]] times
                # the product.
                slope = r * cos(turned)
                c, d = keep * c + slope * a, keep * d + slope * b
                a, b = a + h * c, b + h * d
                theta_dot = (keep * theta_dot + r * sin(turned)
                             - (h_f if theta_dot > 0.0 else -h_f))
                theta += h * theta_dot
        else:
            for _ in range(count):
                theta_dot = (keep * theta_dot + r * sin(theta + phase)
                             - (h_f if theta_dot > 0.0 else -h_f))
                theta += h * theta_dot
        # The hand over those substeps, in closed form (constant acceleration).
        span = count * h
        x += span * x_dot + 0.5 * span * span * u
        x_dot += span * u
        done, j = done + count, j + count
        if j == per:
            frame, j = frame + 1, 0
    return (theta, theta_dot, x, x_dot), (a, b, c, d)


def ideal_propagate(state: np.ndarray, t0: float, t1: float, length: float,
                    commands: CommandHistory, damping: float = 0.0, friction: float = 0.0,
                    substeps: int = PREDICTION_SUBSTEPS) -> np.ndarray:
    """Integrate the filter's pendulum on the commanded hand from t0 to t1 (symplectic Euler,
    by default as the prediction over the delay does)."""
    moved, _ = _integrate(tuple(float(v) for v in state), t0, t1, length, commands, substeps,
                          damping=damping, friction=friction)
    return np.array(moved)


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
        self.state, pendulum_f = _integrate(self.state, self.filter_time,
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
        moved, _ = _integrate(self.state, self.filter_time, now, self.length, self.commands,
                              PREDICTION_SUBSTEPS, damping=self.damping, friction=self.friction)
        return np.array(moved)
