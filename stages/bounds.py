"""Bounds of a settings field, as dataclass field metadata the config validation checks.

A stage's settings dataclass names what values make sense for each quantity it takes; the
pipeline's config validation reads them (`field(metadata=POSITIVE)`), so a bound is written
once, beside the field it constrains.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Bound:
    """A closed or open interval a number (or every number of a list) must lie in."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    infinite_allowed: bool = False  # +inf means something here (an input left out)

    def admits(self, value: float) -> bool:
        """Whether `value` lies inside the interval."""
        if self.low is not None and not (value > self.low if self.low_open else value >= self.low):
            return False
        return self.high is None or (value < self.high if self.high_open else value <= self.high)

    def describe(self) -> str:
        """The interval in words, for an error message."""
        if self.high is None:
            return f"a value {'>' if self.low_open else '>='} {self.low:g}"
        if self.low is None:
            return f"a value {'<' if self.high_open else '<='} {self.high:g}"
        return (f"a value in {'(' if self.low_open else '['}{self.low:g}, {self.high:g}"
                f"{')' if self.high_open else ']'}")


def bounded(bound: Bound) -> dict[str, Any]:
    """Field metadata carrying a bound."""
    return {"bound": bound}


POSITIVE = bounded(Bound(0.0, low_open=True))
NON_NEGATIVE = bounded(Bound(0.0))
FRACTION = bounded(Bound(0.0, 1.0, high_open=True))  # [0, 1)
SHARE = bounded(Bound(0.0, 1.0, low_open=True))  # (0, 1]


def at_least(minimum: int) -> dict[str, Any]:
    """Field metadata of a count (frames, folds, iterations) of at least `minimum`."""
    return bounded(Bound(float(minimum)))
