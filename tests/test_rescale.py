"""Froude rescaling of a demonstration to another pendulum (§7, `demo.rescale`)."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.config import compose
from pipeline.settings.ingest import demo_length_ratio
from pipeline.steps.ingest import ingest_swing_up
from stages.errors import InputError
from stages.ingest.froude import froude_rescaled
from stages.vocabulary import FRAME_DT, GRAVITY

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics


def _half_periods(theta: np.ndarray, dt: float) -> float:
    """The mean time between crossings of hanging (-pi) of a swing."""
    crossings = np.flatnonzero(np.diff(np.sign(theta + np.pi)) != 0)
    return float(np.mean(np.diff(crossings))) * dt


def test_a_free_swing_becomes_the_longer_pendulums_swing():
    """A small free swing of a 0.18 m pendulum, rescaled to 0.72 m (r = 4): it swings with the
    long pendulum's period (twice as long), the same amplitude, the hand's motion 4 times as wide
    at half the frequency, its accelerations unchanged."""
    short, ratio = 0.18, 4.0
    t = np.arange(360) * FRAME_DT
    omega = np.sqrt(GRAVITY / short)
    theta = -np.pi + 0.2 * np.cos(omega * t)
    x = 0.05 * np.sin(2 * np.pi * t)
    robot_t, states, accel = froude_rescaled(t, theta, x, ratio, lam=1e-9)
    assert robot_t[-1] == pytest.approx(2.0 * t[-1], abs=FRAME_DT)
    assert 2 * _half_periods(states[:, 0], FRAME_DT) == pytest.approx(
        2 * np.pi * np.sqrt(ratio * short / GRAVITY), rel=0.01)
    assert np.abs(states[:, 0] + np.pi).max() == pytest.approx(0.2, rel=0.01)
    assert np.abs(states[:, 1]).max() == pytest.approx(0.2 * omega / 2.0, rel=0.01)
    assert np.abs(states[:, 2]).max() == pytest.approx(0.2, rel=0.01)
    assert np.abs(states[:, 3]).max() == pytest.approx(0.05 * 2 * np.pi * 2.0, rel=0.01)
    assert np.abs(accel).max() == pytest.approx(0.05 * (2 * np.pi) ** 2, rel=0.02)


def test_the_demonstration_is_rescaled_to_the_robots_pendulum(demo_files, demo):
    """The synthetic swing-up (0.18 m) for a 0.36 m pendulum: about sqrt(2) as long, twice as
    wide; without demo.rescale it is ingested as recorded."""
    config = compose(["demo.rescale=true", "robot.estimator.length_m=0.36"])
    assert demo_length_ratio(config) == pytest.approx(2.0)
    rescaled = ingest_swing_up(config, demo_files[0])
    assert rescaled.transition * FRAME_DT == pytest.approx(
        np.sqrt(2.0) * demo.transition * FRAME_DT, abs=0.1)
    assert np.abs(rescaled.swing_states[:, 2]).max() == pytest.approx(
        2.0 * np.abs(demo.swing_states[:, 2]).max(), rel=0.05)
    unscaled = ingest_swing_up(compose(["robot.estimator.length_m=0.36"]), demo_files[0])
    np.testing.assert_array_equal(unscaled.states, demo.states)


def test_a_users_recording_needs_its_pendulum_length_to_be_rescaled():
    with pytest.raises(InputError, match="demo.length_m"):
        compose(["demo.rescale=true", "demo.path=conf/demo/recordings/one_pump.csv"])
    config = compose(["demo.rescale=true", "demo.path=x.csv", "demo.length_m=0.5",
                      "demo.rescale_to_m=2.0"])
    assert demo_length_ratio(config) == pytest.approx(4.0)
