"""The synthetic human demonstrator (§2): pumps, hand range, seeds."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.config import compose
from stages.errors import InputError
from stages.ingest.demonstrator import (
    CAPTURE_MARGIN,
    count_half_swings,
    demonstrate_swing_up,
    design_swing_up,
)
from stages.task import capture_depth, in_capture_region

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics


@pytest.fixture(scope="module")
def designs(config, capture, one_pump_solution):
    """The one- and two-pump swing-ups of conf/demo's human (0.18 m pendulum, 0.4 m range)."""
    human = config.demo.demonstrator
    return {1: one_pump_solution,
            2: design_swing_up(2, human.length_m, human.hand_range_m, capture)}


def assert_ends_inside_with_margin(end: np.ndarray, capture: tuple[float, float]) -> None:
    """The end state lies `CAPTURE_MARGIN` inside every bound of the capture region (a
    crossing placed by the integrator, not a float's last bits, decides it is inside)."""
    assert in_capture_region(end, *capture)
    assert capture_depth(end, *capture) == pytest.approx(CAPTURE_MARGIN, abs=1e-6)
    assert in_capture_region(end, *(bound * (1 - 0.5 * CAPTURE_MARGIN) for bound in capture))


def _turning_points(solution) -> int:
    """Sign changes of the pendulum's angular velocity on a dense 1 ms grid."""
    t = np.arange(0.0, solution.t[-1], 1e-3)
    velocity = solution.sol(t)[1]
    velocity = velocity[np.abs(velocity) > 1e-6]
    return int(np.sum(np.sign(velocity[1:]) != np.sign(velocity[:-1])))


@pytest.mark.parametrize("pumps", [1, 2])
def test_number_of_half_swings_before_the_final_rise(designs, capture, pumps):
    solution = designs[pumps]
    assert count_half_swings(solution.y[0]) == pumps
    assert _turning_points(solution) == pumps  # independently of count_half_swings
    # It starts hanging at rest and ends rising to upright inside the capture region.
    np.testing.assert_allclose(solution.y[:, 0], [-np.pi, 0.0, 0.0, 0.0])
    end = solution.y[:, -1]
    assert_ends_inside_with_margin(end, capture)
    assert -capture[0] < end[0] < 0.0 and end[1] > 0.0


@pytest.mark.parametrize("pumps", [1, 2])
def test_swing_up_keeps_the_hand_within_hand_range(config, designs, pumps):
    solution = designs[pumps]
    t = np.linspace(0.0, solution.t[-1], 2000)
    hand = np.abs(solution.sol(t)[2])
    assert hand.max() <= config.demo.demonstrator.hand_range_m
    assert hand.max() > 0.5 * config.demo.demonstrator.hand_range_m  # it does use the range


@pytest.mark.parametrize("pumps", [1, 2])
def test_recorded_demonstration_keeps_the_hand_within_hand_range(config, capture, pumps,
                                                                 clean_recording):
    human = config.demo.demonstrator
    rec = clean_recording if pumps == 1 else demonstrate_swing_up(
        2, human.length_m, human.hand_range_m, capture, human.balance_after_s, 0.0, 0.0,
        np.random.default_rng(0))
    assert np.abs(rec.x).max() <= human.hand_range_m


def test_another_seed_changes_the_noise_not_the_motion(config, capture, clean_recording):
    human = config.demo.demonstrator
    args = (1, human.length_m, human.hand_range_m, capture, human.balance_after_s,
            human.angle_noise_rad, human.position_noise_m)
    first = demonstrate_swing_up(*args, np.random.default_rng(1))
    second = demonstrate_swing_up(*args, np.random.default_rng(2))
    again = demonstrate_swing_up(*args, np.random.default_rng(1))
    np.testing.assert_array_equal(first.theta, again.theta)  # a seed is reproducible
    np.testing.assert_array_equal(first.t, second.t)
    np.testing.assert_array_equal(first.t, clean_recording.t)
    assert not np.array_equal(first.theta, second.theta)
    assert not np.array_equal(first.x, second.x)
    # What differs from the noise-free motion is measurement noise of the configured size.
    for rec in (first, second):
        angle_noise = rec.theta - clean_recording.theta
        hand_noise = rec.x - clean_recording.x
        assert np.std(angle_noise) == pytest.approx(human.angle_noise_rad, rel=0.25)
        assert np.std(hand_noise) == pytest.approx(human.position_noise_m, rel=0.25)
        assert abs(np.mean(angle_noise)) < 4 * human.angle_noise_rad / np.sqrt(rec.t.size)
    assert np.corrcoef(first.theta - clean_recording.theta,
                       second.theta - clean_recording.theta)[0, 1] < 0.3


def test_two_pump_demo_pumps_twice_well_below_upright(capture):
    """conf/demo/two_pump: two pumps, the second peaking over 1 rad from upright (the hardest
    two-pump swing-up all but enters the capture region there), then the rise to upright."""
    human = compose(["demo=two_pump"]).demo.demonstrator
    solution = design_swing_up(human.pumps, human.length_m, human.hand_range_m, capture,
                               human.pump_accel_m_s2)
    assert count_half_swings(solution.y[0]) == 2
    theta = solution.y[0]
    before_rise = theta[: int(np.argmin(theta)) + 1]  # up to the second pump's far turn
    assert np.min(np.abs(np.r_[before_rise, before_rise + 2 * np.pi])) > 1.0
    assert_ends_inside_with_margin(solution.y[:, -1], capture)


@pytest.mark.parametrize("pumps", [1, 2])
def test_the_swing_up_ends_inside_the_configured_capture_region(pumps):
    """The region given is the one ended in, not the paper's 0.5 rad and 3 rad/s."""
    human = compose([]).demo.demonstrator
    tighter = (0.4, 2.5)
    solution = design_swing_up(pumps, human.length_m, human.hand_range_m, tighter)
    assert_ends_inside_with_margin(solution.y[:, -1], tighter)
    paper = design_swing_up(pumps, human.length_m, human.hand_range_m, (0.5, 3.0))
    assert capture_depth(paper.y[:, -1], *tighter) < CAPTURE_MARGIN


def test_a_pumping_acceleration_that_cannot_give_the_pumps_is_refused(capture):
    """A given pump_accel that gives another number of pumps: one line naming the field."""
    with pytest.raises(InputError, match="pump_accel_m_s2"):
        design_swing_up(2, 0.18, 0.4, capture, pump_accel=12.0)
