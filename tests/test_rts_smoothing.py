"""The white-jerk RTS smoother keeps the accelerations a spline's penalty shrinks."""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from stages.ingest.rts_smoothing import smooth_white_jerk
from stages.ingest.smoothing import smooth

FRAME = 1 / 60
DELAY = 0.12  # the camera's delay: samples fall 0.2 frame off the frame grid


@functools.cache
def swing() -> Callable[[np.ndarray], np.ndarray]:
    """A pendulum (0.29 m) driven from hanging by a hand pumping at 12 m/s^2 for 1 s:
    its (theta, theta_dot) at any time of the trial, exactly (dense ODE solution)."""
    def hand(t: float) -> float:
        return 12.0 * np.tanh(4 * np.sin(2 * np.pi * 1.6 * t)) if 0 < t < 1.0 else 0.0

    def pendulum(t: float, s: np.ndarray) -> list[float]:
        return [s[1], -(9.81 * np.sin(s[0]) + hand(t) * np.cos(s[0])) / 0.29]

    return solve_ivp(pendulum, (-0.2, 1.6), [-np.pi, 0.0], dense_output=True, rtol=1e-10,
                     atol=1e-10, max_step=1e-3).sol


def frame_changes(states: np.ndarray) -> np.ndarray:
    """The one-frame changes of theta_dot a task model is fitted to."""
    return np.diff(states[:, 1])


@pytest.fixture(scope="module")
def measured():
    """1.5 s of the swing seen by a 60 Hz camera with 0.01 rad noise, and the frame times."""
    rng = np.random.default_rng(7)
    t = np.arange(0, 1.5, FRAME) - DELAY
    at = np.arange(0, 1.5 - DELAY - 0.1, FRAME)
    theta = swing()(t)[0]
    x = 0.2 * np.sin(4.0 * t)
    return (t, theta + rng.normal(0, 0.01, t.size), x + rng.normal(0, 0.003, t.size), at)


def test_accelerations_are_kept(measured):
    """The velocity changes regress on the true ones with slope 1 +- 3 %; the spline's shrink."""
    t, theta, x, at = measured
    truth = np.diff(swing()(at)[1])
    jerk = frame_changes(smooth_white_jerk(t, theta, x, at, (1000.0, 1e4), (0.01, 0.003)))
    spline = frame_changes(smooth(t, theta, x, at=at, lam=1e-4)[0])
    slope = float(jerk @ truth / (truth @ truth))
    spline_slope = float(spline @ truth / (truth @ truth))
    assert abs(slope - 1) < 0.03
    assert spline_slope < 0.94  # the bias the smoother removes (a heavier penalty, clearer)


def test_states_between_samples(measured):
    """Frame times between the camera's samples get the angle and velocity of the swing there."""
    t, theta, x, at = measured
    states = smooth_white_jerk(t, theta, x, at, (1000.0, 1e4), (0.01, 0.003))
    true_theta, true_velocity = swing()(at)
    assert np.sqrt(np.mean((states[:, 0] - true_theta) ** 2)) < 0.01
    assert np.sqrt(np.mean((states[:, 1] - true_velocity) ** 2)) < 0.4
    assert np.abs(states[:, 2] - 0.2 * np.sin(4.0 * at)).max() < 0.01
