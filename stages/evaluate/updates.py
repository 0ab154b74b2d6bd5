"""How a running task-level search picks its next value (§6.3): bisection or the secant.

Both take the searched parameter's trials so far and the way the last one's energy must move
(`direction`: +1 more, -1 less; a larger value asks for more energy, as every task parameter's
sign convention says). `bisection` is the paper's: fixed steps until one value is known to
undershoot and another to overshoot, then halving. `secant` sizes each step by the realised
miss of the arrival energy (realised minus aimed, a continuous signal): a secant through the
last two trials while no value brackets the aim, regula falsi inside the bracket once one does.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Bisection:
    """The paper's search state: the value, its step, the bracket found so far."""

    value: float
    step: float
    low: float | None
    high: float | None


def bisection(state: Bisection, direction: float, floor: float | None) -> Bisection:
    """The next value: a step of `state.step` the way `direction` says until the outcome has
    flipped, then the midpoint of the bracket; never at or below `floor`."""
    low, high = state.low, state.high
    if direction > 0:
        low = state.value if low is None else max(low, state.value)
    else:
        high = state.value if high is None else min(high, state.value)
    if low is not None and high is not None:
        return Bisection(0.5 * (low + high), 0.5 * (high - low), low, high)
    value = state.value + direction * state.step
    if floor is not None and value <= floor:
        value = 0.5 * (state.value + floor)  # halfway to the floor, never past it
    return Bisection(value, state.step, low, high)


@dataclass(frozen=True)
class SecantSettings:
    """The secant's limits and its slope before two trials measure one."""

    max_step: float
    min_step: float
    tolerance: float  # |miss| below it is no measure of how far: a min_step the verdict's way
    slope: float  # d(realised arrival energy)/d(value) expected until two trials measure it
    margin: float = 0.2  # a move between two trials keeps this share of their gap from each


def signed_miss(miss: float, direction: float, tolerance: float) -> float:
    """The miss with the sign the trial's verdict gives (-: short of energy), at least
    `tolerance` in size: the verdict (went over the top, fell back) is certain, the realised
    energy at the hand-over is an estimate."""
    return -direction * max(abs(miss) if miss * direction < 0 else 0.0, tolerance)


def secant(points: list[tuple[float, float]], direction: float, settings: SecantSettings,
           floor: float | None) -> float:
    """The next value from the search's trials so far, (value, signed miss) in order, the
    last being the trial just run.

    Only the last two trials count: the model is refitted after every trial, so what an
    older trial's value gave says little about what it gives now. A secant through them
    where the larger value gave more energy (else `settings.slope`), the move clamped to
    [min_step, max_step]; between two trials that missed on opposite sides the move stays
    inside their gap (the midpoint where the larger value gave less energy).
    """
    value, miss = points[-1]
    slope = settings.slope
    if len(points) >= 2 and points[-2][0] != value:
        (before, missed_before) = points[-2]
        measured = (miss - missed_before) / (value - before)
        if miss * missed_before < 0:
            if measured <= 0:
                return 0.5 * (value + before)
            low, high = sorted((value, before))
            gap = settings.margin * (high - low)
            return min(max(value - miss / measured, low + gap), high - gap)
        if measured > 0:
            slope = measured
    move = min(max(abs(miss) / slope, settings.min_step), settings.max_step)
    following = value + direction * move
    if floor is not None and following <= floor:
        following = 0.5 * (value + floor)  # halfway to the floor, never past it
    return following
