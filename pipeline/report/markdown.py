"""Markdown pieces of the report: tables, and how numbers and settings are written in them."""

from __future__ import annotations

import statistics


def table(header: list[str], rows: list[list[str]]) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c).replace("|", "/") for c in row) + " |" for row in rows]
    return "\n".join(lines)


def trials_text(value: int | None) -> str:
    """A trial count, '–' for no success."""
    return "–" if value is None else str(value)


def median_trials_text(middle: float | None) -> str:
    """A median trial to success as measured (5.5 stays 5.5), '–' for never."""
    return "–" if middle is None else f"{middle:g}"


def range_text(values: list[float | int | None], digits: int = 0) -> str:
    """'a-b' over the known values (failures left out), '–' if none."""
    known = [v for v in values if v is not None]
    if not known:
        return "–"
    low, high = min(known), max(known)
    return f"{low:.{digits}f}" if low == high else f"{low:.{digits}f}-{high:.{digits}f}"


def range_note(values: list[float | int | None], digits: int = 0) -> str:
    """' (range a-b)' over the known values, '' unless there are two or more: one seed has none."""
    known = [v for v in values if v is not None]
    return f" (range {range_text(known, digits)})" if len(known) > 1 else ""


def summary_text(values: list[float | None], digits: int) -> str:
    """One seed's value as it is; several as 'median m (range a-b)'; '–' if none."""
    known = [v for v in values if v is not None]
    if len(known) < 2:
        return median_text(known, digits)
    return f"median {median_text(known, digits)}{range_note(known, digits)}"


def counted(n: int, noun: str) -> str:
    """'1 job', '2 jobs': a count with its noun in the right number."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def per_seed_text(outcomes: dict[int, int | None]) -> str:
    """Each seed's trial of first success in words: 'seed 0: trial 2, seed 1: none'."""
    return ", ".join(f"seed {seed}: {'none' if k is None else f'trial {k}'}"
                     for seed, k in outcomes.items())


def median_text(values: list[float | None], digits: int) -> str:
    """Median of the known values, '–' if none."""
    known = [v for v in values if v is not None]
    return "–" if not known else f"{statistics.median(known):.{digits}f}"


def number_text(value, digits: int) -> str:
    """A number with fixed digits, '-' for none."""
    return "-" if value is None else f"{value:.{digits}f}"


def short_text(value, width: int = 40) -> str:
    """A setting's value for a label, cut to `width` characters."""
    text = str(value)
    return text if len(text) <= width else text[: width - 1] + "…"
