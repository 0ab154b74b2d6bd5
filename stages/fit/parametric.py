"""Eq. 1, the parametric task model, by linear regression on window sums of the rows.

    theta_dot[k+1] = (1 - a1) theta_dot[k] + a2 (sin theta[k] + u[k] cos theta[k] / g),

fitted on the swing-up segments of all robot trials so far, with the commanded hand
acceleration as u (so the model absorbs the robot's tracking errors, as the paper notes).
"""

from __future__ import annotations

import numpy as np

from stages.fit.regression import linear_coefficients
from stages.fit.rows import FRAME, THETA_DOT_K, THETA_DOT_NEXT, THETA_K, THETA_NEXT, TRIAL, U_K
from stages.vocabulary import FRAME_DT, GRAVITY, TaskModel


def model_angle(theta: np.ndarray, theta_dot: np.ndarray, angle_at: str) -> np.ndarray:
    """The angle at which Eq. 1's gravity and hand terms are evaluated for frame k.

    "frame_start" is the paper's literal theta_k. "mid_frame" is theta_k + dt theta_dot_k / 2:
    at 60 Hz the fast upswing moves theta by up to 0.17 rad in a frame, and the start-of-frame
    angle biases the regression (the gravity and hand coefficients, one a2 in Eq. 1, come out
    further apart when fitted separately), which the planner's sensitivity near upright turns
    into overshoot.
    """
    if angle_at == "mid_frame":
        return theta + 0.5 * FRAME_DT * theta_dot
    return theta


def window_sums(rows: np.ndarray, angle_at: str, window: int, friction: bool = False
                ) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 1 summed over `window` consecutive frames: regressors and targets for (a1, a2).

    Summing theta_dot[m+1] - theta_dot[m] = -a1 theta_dot[m] + a2 f[m] over frames k..k+w-1
    gives theta_dot[k+w] - theta_dot[k] = -a1 (theta[k+w] - theta[k]) / dt + a2 sum f[m]. The
    regressors then come from angles and the exact commands, not from estimated velocities,
    whose noise biases a one-step regression on them (errors in variables); the longer sum
    also averages the noise of the target. Windows never cross a gap (a left-out frame) or a
    trial boundary. With `friction`, a third regressor for a dry friction's deceleration of
    phi rad/s^2, -phi dt sign(theta_dot[m]) a frame: -dt times the sum of the frames' signs of
    motion (from the angles).
    """
    gravity_term = _gravity_term(rows, angle_at)
    motion = np.sign(rows[:, THETA_NEXT] - rows[:, THETA_K])
    regressors, targets = [], []
    for start in range(len(rows) - window + 1):
        end = start + window - 1
        block = rows[start : end + 1]
        if block[-1, TRIAL] != block[0, TRIAL] or block[-1, FRAME] - block[0, FRAME] != end - start:
            continue
        targets.append(rows[end, THETA_DOT_NEXT] - rows[start, THETA_DOT_K])
        regressors.append([-(rows[end, THETA_NEXT] - rows[start, THETA_K]) / FRAME_DT,
                           gravity_term[start : end + 1].sum()]
                          + ([-FRAME_DT * motion[start : end + 1].sum()] if friction else []))
    return np.array(regressors).reshape(-1, 3 if friction else 2), np.array(targets)


def _gravity_term(rows: np.ndarray, angle_at: str) -> np.ndarray:
    """sin(theta) + u cos(theta) / g of Eq. 1 for each row."""
    theta = model_angle(rows[:, THETA_K], rows[:, THETA_DOT_K], angle_at)
    return np.sin(theta) + rows[:, U_K] * np.cos(theta) / GRAVITY


def eq1_regression_data(rows: np.ndarray, angle_at: str, window: int
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 1's regressors and targets on `window`-frame sums (see `window_sums`).

    One-frame sums where the rows hold too few whole windows.
    """
    features, targets = window_sums(rows, angle_at, window)
    if len(targets) < 2:
        features, targets = window_sums(rows, angle_at, 1)
    return features, targets


def fit_parametric(rows: np.ndarray, angle_at: str = "mid_frame", window: int = 6) -> TaskModel:
    """Eq. 1 by linear regression (no intercept) on `window`-frame sums (see `window_sums`)."""
    features, targets = eq1_regression_data(rows, angle_at, window)
    alpha1, alpha2 = (float(v) for v in linear_coefficients(features, targets))
    return TaskModel(kind="parametric", alpha1=alpha1, alpha2=alpha2, n_frames=int(len(rows)),
                     angle_at=angle_at)


def eq1_residual(rows: np.ndarray, angle_at: str = "mid_frame", window: int = 6) -> float:
    """RMS residual (rad/s) of Eq. 1's regression on `window`-frame sums of the rows.

    What `fit_parametric`'s fit leaves unexplained in the rows.
    """
    features, targets = eq1_regression_data(rows, angle_at, window)
    if len(targets) < 2:
        return float("nan")
    coefficients = linear_coefficients(features, targets)
    return float(np.sqrt(np.mean((features @ coefficients - targets) ** 2)))
