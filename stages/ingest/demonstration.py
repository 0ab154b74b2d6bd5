"""Stage `ingest` of a swing-up: the recorded demonstration's states and its swing-up segment."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from stages.errors import InputError
from stages.ingest.froude import froude_rescaled
from stages.ingest.recording import read_recording
from stages.ingest.smoothing import smooth
from stages.task import in_capture_region
from stages.vocabulary import Demonstration

# The shortest swing-up (s) accepted as a demonstration.
MIN_SWING_S = 0.3


def ingest_demonstration(
    path: Path | str, capture_angle: float, capture_velocity: float, lam: float | None = 1e-5,
    length_ratio: float = 1.0,
) -> Demonstration:
    """Stage `ingest`: the demonstration with estimated states and its swing-up segment.

    With `length_ratio` other than 1 the swing-up is Froude-rescaled to a pendulum that many
    times as long (`froude_rescaled`) before it is segmented.
    """
    return demonstration_of(str(path), *read_recording(path), capture_angle, capture_velocity,
                            lam, length_ratio)


def demonstration_of(
    source: str, t: np.ndarray, theta: np.ndarray, x: np.ndarray, capture_angle: float,
    capture_velocity: float, lam: float | None = 1e-5, length_ratio: float = 1.0,
) -> Demonstration:
    """`ingest_demonstration` of positions already read (a tracked video's), with every
    refusal naming `source`."""
    if abs(theta[0] + np.pi) > 0.6:
        raise InputError(
            f"{source}: starts at theta = {theta[0]:.2f} rad, expected hanging at -pi "
            "(theta = 0 upright)"
        )
    if length_ratio == 1.0:
        states, accel = smooth(t, theta, x, lam=lam)
    else:
        t, states, accel = froude_rescaled(t, theta, x, length_ratio, lam)
    # The robot's hand starts at the centre of its workspace: positions relative to the start.
    states[:, 2] -= states[0, 2]
    captured = np.flatnonzero(in_capture_region(states, capture_angle, capture_velocity))
    if captured.size == 0:
        raise InputError(
            f"{source}: never enters the capture region (within {capture_angle} rad of upright, "
            f"|theta_dot| < {capture_velocity} rad/s): not a swing-up"
        )
    transition = int(captured[0])
    if t[transition] < MIN_SWING_S:
        raise InputError(
            f"{source}: swing-up of {t[transition]:.2f} s, expected at least {MIN_SWING_S} s"
        )
    return Demonstration(source=source, t=t, states=states, accel=accel,
                         transition=transition)
