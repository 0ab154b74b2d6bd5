"""The robot's servo as its encoders see it: a second-order model of the hand's response."""

from __future__ import annotations

import numpy as np

from stages.vocabulary import TrialRecord


def fit_servo(records: list[TrialRecord]) -> np.ndarray | None:
    """The servo as its encoders see it: a[k] = p1 a[k-1] + p2 a[k-2] + b0 u[k] + b1 u[k-1].

    u the commanded and a the realised hand acceleration per frame, by least squares over the
    open-loop frames of the trials so far (away from the workspace limits); None without data.
    The balance controller (Eq. 5) is designed with it: Eq. 3 was fitted to a human hand that
    does what it means to, the robot's hand lags its commands, and a catch designed without
    the lag can run the hand into its workspace limit.
    """
    rows, targets = [], []
    for record in records:
        n = record.open_loop_frames
        if record.switch_frame >= 0:
            n = min(n, record.switch_frame)
        u, a = record.commanded, record.hand_accel
        for k in range(2, n):
            if not record.at_limit[k - 2: k + 2].any():
                rows.append((a[k - 1], a[k - 2], u[k], u[k - 1]))
                targets.append(a[k])
    if len(rows) < 8:
        return None
    return np.linalg.lstsq(np.array(rows), np.array(targets), rcond=None)[0]


def plannable_servo(servo: np.ndarray | None) -> list[float] | None:
    """The servo model if the planner can drive the hand through it, or None.

    It can if the model is stable: both poles inside the unit circle.
    """
    if servo is None:
        return None
    p1, p2, _, _ = servo
    if np.max(np.abs(np.roots([1.0, -p1, -p2]))) >= 1.0:
        return None
    return [float(v) for v in servo]
