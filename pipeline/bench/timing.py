"""Medians of repeated timings, two calls alternately, and a power law's exponent."""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable


def timed(call: Callable[[], object], repeats: int, warmup: int = 1) -> tuple[float, object]:
    """Median wall time (s) of `call` over `repeats` runs after `warmup` runs, and its result."""
    result = None
    for _ in range(warmup):
        result = call()
    times = []
    for _ in range(repeats):
        begin = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - begin)
    return statistics.median(times), result


def timed_side_by_side(first: Callable[[], object], second: Callable[[], object],
                       repeats: int) -> tuple[tuple[float, object], tuple[float, object]]:
    """`timed` for two calls run alternately, so that both see the same load on the machine."""
    results = [first(), second()]  # warm-up
    times: tuple[list[float], list[float]] = ([], [])
    for _ in range(repeats):
        for i, call in enumerate((first, second)):
            begin = time.perf_counter()
            results[i] = call()
            times[i].append(time.perf_counter() - begin)
    return ((statistics.median(times[0]), results[0]),
            (statistics.median(times[1]), results[1]))




def growth(points: list[tuple], column: int) -> float:
    """The exponent b of a power law t = a n^b fitted through the first and last point."""
    (n0, *first), (n1, *last) = points[0], points[-1]
    return math.log(last[column - 1] / first[column - 1]) / math.log(n1 / n0)
