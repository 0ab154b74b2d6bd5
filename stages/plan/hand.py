"""The hand's motion for planned commands through an identified servo model."""

from __future__ import annotations

import numpy as np


def hand_motion(servo: list[float], commands: np.ndarray) -> np.ndarray:
    """The hand's accelerations for commands (per frame, along axis 0) through a servo model.

    Beyond the paper: Eq. 1 fitted with the commanded acceleration cannot represent the
    servo's lag, and on plants whose actuator lags its plans undershoot; with
    model.hand_from = encoders the model is fitted on the hand's own accelerations and the
    plan drives them through the servo identified on the trials (`stages.fit.fit_servo`).
    """
    # Imported here: scipy.signal takes 0.8 s to import, and most plans have no servo model.
    from scipy.signal import lfilter

    p1, p2, b0, b1 = servo
    return lfilter([b0, b1], [1.0, -p1, -p2], commands, axis=0)
