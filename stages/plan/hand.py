"""The hand's motion for planned commands through an identified servo model."""

from __future__ import annotations

import numpy as np


def hand_motion(servo: list[float], commands: np.ndarray) -> np.ndarray:
    """The hand's accelerations for commands (per frame, along axis 0) through a servo model.

    Beyond the paper: Eq. 1 fitted with the commanded acceleration cannot represent the
    servo's lag (measured on drawn plants with 0.031-0.040 s of actuator lag: every plan
    undershot, the Δθ search short of the energy by trial 8); with model.hand_from = encoders
    the model is fitted on the hand's own accelerations and the plan drives them through
    the servo identified on the trials (`stages.fit.fit_servo`): on two of those plants trial
    2 succeeds, over 50 drawn plants 43 succeed instead of 39 (README, Robustness).
    """
    from scipy.signal import lfilter  # here: scipy.signal takes 0.3 s to import, most plans none

    p1, p2, b0, b1 = servo
    return lfilter([b0, b1], [1.0, -p1, -p2], commands, axis=0)
