"""The paper's results (Atkeson & Schaal 1997, §6.1-6.3), each measured on our configurations."""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable
from dataclasses import dataclass

from pipeline.report.configurations import CHOICES, Configuration, matching, pooled
from pipeline.report.jobs import Job
from pipeline.report.markdown import (
    median_text,
    median_trials_text,
    range_note,
    summary_text,
    table,
)


def first_stall(job: Job) -> int | None:
    """The first trial recorded as stalled (no rise, frozen model or frozen plan)."""
    return next((t["trial"] for t in job.summary["trials"] if t.get("stalled")), None)


@dataclass(frozen=True)
class Claim:
    """One of the paper's results: which jobs it is about, its number, how ours is measured."""

    what: str
    paper: str
    select: dict
    measure: Callable[[Configuration], tuple[str, str]]  # (ours, difference)
    # The choices that make a row: trial 1 (and the model fitted to it) does not depend on
    # the adjustment, so those claims pool the adjustments' jobs of a seed.
    rows_by: tuple[str, ...] = CHOICES


def _success_measure(paper_trial: int | None) -> Callable[[Configuration], tuple[str, str]]:
    """Trials to success: median (range) over seeds, against the paper's trial."""

    def measure(config: Configuration) -> tuple[str, str]:
        """Ours and the difference for one configuration."""
        outcomes = config.outcomes()
        ok = sum(v is not None for v in outcomes)
        middle = config.median()
        ours = (f"median {median_trials_text(middle)}{range_note(outcomes)}, "
                f"{ok}/{len(outcomes)} succeed by trial {config.max_trials}")
        if paper_trial is None:
            return ours, ""
        if middle is None:
            return ours, f"most seeds never succeed; the paper succeeds on trial {paper_trial}"
        delta = middle - paper_trial
        return ours, ("same trial as the paper" if delta == 0 else
                      f"{abs(delta):g} trial{'s' if abs(delta) != 1 else ''} "
                      f"{'later' if delta > 0 else 'earlier'} than the paper")

    return measure


def _imitation_measure(config: Configuration) -> tuple[str, str]:
    """Trial 1 (imitation): success count and highest point."""
    firsts = [j.trial(1) for j in config.jobs]
    firsts = [t for t in firsts if t]
    ok = sum(bool(t["success"]) for t in firsts)
    heights = [t["max_height"] for t in firsts]
    ours = (f"{ok}/{len(firsts)} succeed; highest point {summary_text(heights, 2)}"
            " (0 hanging, 1 upright)")
    return ours, "as in the paper" if ok == 0 else f"{ok} imitations succeed, the paper's fail"


def _alpha_measure(config: Configuration) -> tuple[str, str]:
    """Eq. 1 fitted to trial 1 (the model of trial 2): a1, a2 against 0.0056, 0.5506."""
    seconds = [j.trial(2) for j in config.jobs]
    a1 = [t["alpha1"] for t in seconds if t and t.get("alpha1") is not None]
    a2 = [t["alpha2"] for t in seconds if t and t.get("alpha2") is not None]
    if not a1:
        return "no trial 2", ""
    m1, m2 = statistics.median(a1), statistics.median(a2)
    ours = f"a1 {m1:.4f}{range_note(a1, 4)}, a2 {m2:.4f}{range_note(a2, 4)}"
    return ours, f"a1 {100 * (m1 / 0.0056 - 1):+.0f}%, a2 {100 * (m2 / 0.5506 - 1):+.1f}%"


def _halfway_measure(config: Configuration) -> tuple[str, str]:
    """Trial 2's highest point (the paper's nonparametric trial 2 gets half way)."""
    seconds = [j.trial(2) for j in config.jobs]
    heights = [t["max_height"] for t in seconds if t]
    up = sum(bool(t["success"]) for t in seconds if t)
    ours = (f"highest point {summary_text(heights, 2)}, "
            f"{up}/{len(heights)} succeed on trial 2")
    if not heights:
        return ours, ""
    middle = statistics.median(heights)
    return ours, f"median {abs(middle - 0.5):.2f} {'below' if middle < 0.5 else 'above'} half way"


def _stall_measure(paper_trial: int) -> Callable[[Configuration], tuple[str, str]]:
    """Pure model-based learning: successes, and the first trial recorded as a stall."""

    def measure(config: Configuration) -> tuple[str, str]:
        """Ours and the difference for one configuration."""
        outcomes = config.outcomes()
        ok = sum(v is not None for v in outcomes)
        stalls = [first_stall(j) for j in config.jobs]
        ours = (f"{ok}/{len(outcomes)} succeed by trial {config.max_trials}; first stall "
                f"recorded on trial {median_text(stalls, 0)}{range_note(stalls)}")
        if ok == 0:
            middle = statistics.median([s for s in stalls if s is not None] or [math.nan])
            if math.isnan(middle):
                return ours, "never succeeds, but no stall recorded"
            return ours, (f"stalls as in the paper; {abs(middle - paper_trial):g} trials "
                          f"{'later' if middle > paper_trial else 'earlier'}"
                          if middle != paper_trial else "stalls on the same trial as the paper")
        return ours, f"{ok} seeds succeed without adjustment; the paper's run stalls"

    return measure


CLAIMS = (
    Claim("Imitation of the demonstrated hand motion fails (trial 1, Figures 5-6 dashed)",
          "fails", {"demo.name": "one_pump"}, _imitation_measure, CHOICES[:2]),
    Claim("Imitation fails, two-pump demonstration", "fails", {"demo.name": "two_pump"},
          _imitation_measure, CHOICES[:2]),
    Claim("Eq. 1 fitted to trial 1, one-pump (§6.1)", "a1 = 0.0056, a2 = 0.5506",
          {"demo.name": "one_pump", "model.kind": "parametric"}, _alpha_measure, CHOICES[:3]),
    Claim("One-pump, parametric model: swing-up succeeds (Figure 5)", "trial 2",
          {"demo.name": "one_pump", "model.kind": "parametric"}, _success_measure(2)),
    Claim("One-pump, nonparametric: trial 2 gets part of the way (Figure 6)", "half way up",
          {"demo.name": "one_pump", "model.kind": "nonparametric"}, _halfway_measure,
          CHOICES[:3]),
    Claim("One-pump, nonparametric model: swing-up succeeds (Figure 6)", "trial 3",
          {"demo.name": "one_pump", "model.kind": "nonparametric"}, _success_measure(3)),
    Claim("Two-pump, parametric, no adjustment: learning stalls (Figure 7, Table 1)",
          "no improvement after trial 3",
          {"demo.name": "two_pump", "model.kind": "parametric", "adjust.strategy": "none"},
          _stall_measure(3)),
    Claim("Two-pump, nonparametric, no adjustment: learning stalls (Figure 8)",
          "no improvement after trial 5",
          {"demo.name": "two_pump", "model.kind": "nonparametric", "adjust.strategy": "none"},
          _stall_measure(5)),
    Claim("Two-pump, parametric with Δθ search: succeeds (Figure 9, Table 1)", "trial 5",
          {"demo.name": "two_pump", "model.kind": "parametric",
           "adjust.strategy": "delta_theta"}, _success_measure(5)),
    Claim("Two-pump, nonparametric with c search: succeeds (Figure 10)", "trial 6",
          {"demo.name": "two_pump", "model.kind": "nonparametric", "adjust.strategy": "c"},
          _success_measure(6)),
    # The paper ran each search with one model only; the other pairings, against its numbers.
    Claim("Two-pump, parametric with c search: succeeds (the paper's c run, Figure 10, is "
          "nonparametric)", "trial 6",
          {"demo.name": "two_pump", "model.kind": "parametric", "adjust.strategy": "c"},
          _success_measure(6)),
    Claim("Two-pump, nonparametric with Δθ search: succeeds (the paper's Δθ run, Figure 9, is "
          "parametric)", "trial 5",
          {"demo.name": "two_pump", "model.kind": "nonparametric",
           "adjust.strategy": "delta_theta"}, _success_measure(5)),
)


def claims_table(configurations: list[Configuration]) -> str:
    """The paper's results beside ours, one row per matching configuration."""
    rows = []
    for claim in CLAIMS:
        found = pooled(matching(configurations, claim.select), claim.rows_by)
        if not found:
            rows.append([claim.what, claim.paper, "not run", "", ""])
        for c in found:
            ours, difference = claim.measure(c)
            rows.append([claim.what, claim.paper, c.label, ours, difference])
    return table(["result", "paper", "our configuration", "ours", "difference"], rows)
