"""The hand's safety envelope: the accelerations after which it can still stop in its workspace."""

from __future__ import annotations

import math

from stages.vocabulary import FRAME_DT


def braking_envelope(position: float, velocity: float, limit: float, accel_limit: float,
                     h: float = FRAME_DT) -> tuple[float, float]:
    """The accelerations for the next frame after which the hand can still stop within ±limit.

    A constant acceleration u over a frame, then braking at `accel_limit`, takes the hand
    reference furthest out either at its stopping point p1 + v1^2 / (2 accel_limit) (still moving
    out at the frame's end, velocity v1) or at the frame's own turning point; both grow with u.
    The bounds keep that furthest point within ±limit and u within ±accel_limit. A reference
    that can stop keeps a non-empty range (braking at the limit leaves the stopping point
    where it was), so whatever is commanded, the hand is never sent beyond its workspace.
    """
    a = accel_limit

    def highest(p: float, v: float) -> float:
        """The largest u keeping the motion's furthest point towards +limit at or below it."""
        coast = p + 0.5 * h * v - limit  # where the frame ends if it ends at rest, minus limit
        if coast <= 0.0:  # still moving out after the frame: its stopping point is the bound
            v1 = 0.5 * (math.sqrt((a * h) ** 2 - 8.0 * a * coast) - a * h)
            return (v1 - v) / h
        # It must turn within this frame (v > 0): its turning point p + v^2 / (2 |u|) bounds it.
        return -v * v / (2.0 * max(limit - p, 1e-12))

    # Plain floats (math, min/max): this runs every frame, and numpy's scalar calls cost more
    # than the arithmetic.
    upper = highest(position, velocity)
    lower = -highest(-position, -velocity)
    return float(min(max(lower, -a), a)), float(min(max(upper, -a), a))
