"""Balancing data (§5): a recorded balancing hand's states and accelerations near upright."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from stages.errors import InputError
from stages.ingest.recording import read_recording
from stages.ingest.smoothing import smooth
from stages.vocabulary import BalanceData


def ingest_balancing(path: Path | str, lam: float | None) -> BalanceData:
    """Balancing data (§5): estimated states and hand accelerations near upright.

    A one-step regression on smoothed data suffers from errors in its inputs: with the
    per-signal cross-validated smoothing the Eq. 3 fit is biased badly, so balancing data are
    smoothed with one explicit penalty `lam` for both signals (a human's balancing hand
    moves below about 3 Hz, which that penalty keeps).
    """
    t, theta, x = read_recording(path)
    if np.max(np.abs(theta)) > 1.0:
        raise InputError(
            f"{path}: theta reaches {np.max(np.abs(theta)):.2f}, expected balancing data in "
            "radians near upright (|theta| < 1; degrees?)"
        )
    states, accel = smooth(t, theta, x, lam=lam)
    return BalanceData(source=str(path), states=states, accel=accel)
