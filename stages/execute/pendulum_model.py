"""The estimator's pendulum (§3): the idealised pendulum, with the losses fitted to the trials,
driven by the hand's recorded accelerations.

The filter's prediction between measurements and over the vision delay integrates it
(`stages.execute.estimator`), and so does the learner's model of its catch
(`stages.execute.catch_model`), which runs the executor's laws on the model the estimator
predicts with.
"""

from __future__ import annotations

import math

import numpy as np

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
        # `integrate`), g sin(theta) + u cos(theta) = |(g, u)| sin(theta + atan2(u, g)).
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


def integrate(state: tuple[float, float, float, float], t0: float, t1: float, length: float,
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
    moved, _ = integrate(tuple(float(v) for v in state), t0, t1, length, commands, substeps,
                          damping=damping, friction=friction)
    return np.array(moved)
