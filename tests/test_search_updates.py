"""How a running task-level search moves (§6.3): the secant on the realised arrival miss."""

from __future__ import annotations

import pytest

from stages.evaluate.updates import Bisection, SecantSettings, bisection, secant, signed_miss

LIMITS = SecantSettings(max_step=0.3, min_step=0.05, tolerance=0.01, slope=1.0)


def test_the_first_move_is_the_miss_over_the_assumed_slope_within_the_limits():
    """One trial: short by 0.1 in energy at slope 1 moves +0.1; a larger miss moves at most
    max_step, a smaller one at least min_step."""
    assert secant([(0.0, -0.1)], +1.0, LIMITS, None) == pytest.approx(0.1)
    assert secant([(0.0, -0.8)], +1.0, LIMITS, None) == pytest.approx(0.3)
    assert secant([(0.0, 0.02)], -1.0, LIMITS, None) == pytest.approx(-0.05)


def test_two_trials_on_one_side_measure_the_slope():
    """Short by 0.12 at 0, by 0.06 at 0.1: 0.6 per unit, so 0.1 more reaches the aim."""
    assert secant([(0.0, -0.12), (0.1, -0.06)], +1.0, LIMITS, None) == pytest.approx(0.2)


def test_a_slope_of_the_wrong_sign_falls_back_to_the_assumed_one():
    """More of the value gave less energy (the model changed between the trials): the
    assumed slope sizes the move."""
    assert secant([(0.0, -0.05), (0.1, -0.08)], +1.0, LIMITS, None) == pytest.approx(0.18)


def test_two_trials_either_side_interpolate_between_them():
    """Short by 0.1 at 0, over by 0.05 at 0.3: the secant's root at 0.2."""
    assert secant([(0.0, -0.1), (0.3, 0.05)], -1.0, LIMITS, None) == pytest.approx(0.2)


def test_an_interpolation_keeps_off_the_trials_themselves():
    """A root next to one trial is moved a fifth of the gap inside."""
    assert secant([(0.0, -0.001), (0.3, 0.5)], -1.0, LIMITS, None) == pytest.approx(0.06)


def test_either_side_with_the_larger_value_short_halves_between_them():
    """Over at 0, short at 0.3: the trials scatter more than the value moves them."""
    assert secant([(0.0, 0.05), (0.3, -0.05)], +1.0, LIMITS, None) == pytest.approx(0.15)


def test_only_the_last_two_trials_count():
    """A bracket from older trials (fitted on less data) does not hold the search: over by
    0.3 at 0.15 and by 0.1 at 0.05 is 2 per unit, so the next value leaves [0, 0.3]'s inside."""
    points = [(0.0, -0.2), (0.3, 0.2), (0.15, 0.3), (0.05, 0.1)]
    assert secant(points, -1.0, LIMITS, None) == pytest.approx(0.0)


def test_the_floor_is_approached_halfway_never_reached():
    values = [secant([(-0.4, 0.3)], -1.0, LIMITS, -0.5)]
    values.append(secant([(values[-1], 0.3)], -1.0, LIMITS, -0.5))
    assert values == pytest.approx([-0.45, -0.475])


@pytest.mark.parametrize(("miss", "direction", "signed"),
                         [(-0.1, +1.0, -0.1), (0.1, -1.0, 0.1), (0.001, -1.0, 0.01),
                          (0.1, +1.0, -0.01), (-0.2, -1.0, 0.01)])
def test_the_verdict_gives_the_miss_its_sign(miss, direction, signed):
    """The realised energy is an estimate; the verdict (over the top or fallen back) is not:
    where they disagree, the miss is the tolerance the verdict's way."""
    assert signed_miss(miss, direction, 0.01) == pytest.approx(signed)


def test_bisection_steps_until_the_outcome_flips_then_halves():
    state = Bisection(0.5, 0.2, low=0.0, high=None)
    state = bisection(state, +1.0, None)
    assert (state.value, state.low, state.high) == (pytest.approx(0.7), 0.5, None)
    state = bisection(state, -1.0, None)
    assert (state.value, state.step) == (pytest.approx(0.6), pytest.approx(0.1))
