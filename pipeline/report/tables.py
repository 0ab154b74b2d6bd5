"""The report's tables of our runs: trials to success, variants, Table 1, adjust=auto choices."""

from __future__ import annotations

from pipeline.report.configurations import Configuration, matching
from pipeline.report.markdown import (
    median_trials_text,
    number_text,
    per_seed_text,
    range_text,
    short_text,
    table,
    trials_text,
)

# How the report names the task parameters (§6.3; the terminal velocity shift in rad/s).
PARAMETER_SYMBOLS = {"delta_theta": "Δθ", "terminal_velocity": "Δω", "c": "c"}

# Table 1 of the paper: parametric model, two-pump demonstration, Δθ search from trial 4.
PAPER_TABLE_1 = {1: (None, None, None), 2: (0.0063, 0.5546, 0.0), 3: (0.0082, 0.5631, 0.0),
                 4: (0.0085, 0.5651, 0.5), 5: (0.0083, 0.5680, 0.7)}


def success_table(configurations: list[Configuration]) -> str:
    """Trials to success per configuration: median, range, per seed."""
    rows = []
    for c in configurations:
        outcomes = c.outcomes()
        middle = c.median()
        rows.append([c.label, str(len(c.jobs)), f"{sum(v is not None for v in outcomes)}",
                     median_trials_text(middle),
                     range_text(outcomes) if len(c.jobs) > 1 else "one seed",
                     per_seed_text({j.seed: j.trials_to_success for j in c.jobs})])
    return table(["configuration", "seeds", "succeeded", "median", "range",
                   "trial of first success, per seed (none: not by trials.max)"], rows)


def variants_text(configurations: list[Configuration]) -> list[str]:
    """The settings of each numbered variant (configurations that differ in many settings)."""
    numbered = [c for c in configurations if len(c.differences) > 2]  # see `group`
    if not numbered:
        return []
    rows = [[c.label, ", ".join(f"{k}={short_text(v, 60)}" for k, v in c.differences.items())]
            for c in numbered]
    return ["Variants, and the settings that set them apart:",
            table(["configuration", "settings"], rows)]


def table_1(configurations: list[Configuration]) -> list[str]:
    """Table 1 analogues: a1, a2, Δθ per trial of each parametric two-pump Δθ configuration."""
    found = matching(configurations, {"demo.name": "two_pump", "model.kind": "parametric",
                                      "adjust.strategy": "delta_theta"})
    tables = []
    for c in found:
        job = c.representative()
        rows = []
        for t in job.summary["trials"]:
            paper = PAPER_TABLE_1.get(t["trial"], (None, None, None))
            rows.append([str(t["trial"]), number_text(t.get("alpha1"), 4), number_text(paper[0], 4),
                         number_text(t.get("alpha2"), 4), number_text(paper[1], 4),
                         number_text(t.get("delta_theta"), 3), number_text(paper[2], 1),
                         t["outcome"], f"{t['max_height']:.2f}",
                         t.get("stall_reasons") or ""])
        text = table(["trial", "a1", "paper a1", "a2", "paper a2", "Δθ", "paper Δθ", "outcome",
                       "highest point", "stall recorded"], rows)
        tables.append(f"{c.label}, seed {job.seed} (the median job):\n\n{text}")
    return tables


def choice_tables(configurations: list[Configuration]) -> list[str]:
    """Per adjust=auto configuration and seed: the parameter chosen, why, and its search."""
    tables = []
    for c in matching(configurations, {"adjust.strategy": "auto"}):
        rows = []
        for job in c.jobs:
            trials = job.summary["trials"]
            chose = next((t for t in trials if t.get("chosen")), None)
            scores = ", ".join(
                f"{PARAMETER_SYMBOLS.get(name, name)} {chose[f'choice_score_{name}']:+.2f}"
                for name in PARAMETER_SYMBOLS if chose and f"choice_score_{name}" in chose)
            searched = [t for t in trials if t.get("searched")]
            values = ", ".join(f"trial {t['trial']}: {t[t['searched']]:g}" for t in searched)
            rows.append([str(job.seed), str(chose["trial"]) if chose else "–",
                         PARAMETER_SYMBOLS.get(chose["chosen"], chose["chosen"]) if chose else "–",
                         scores, values, trials_text(job.trials_to_success)])
        tables.append(f"{c.label}:\n\n" + table(
            ["seed", "chosen after trial", "parameter", "scores", "values tried",
             "trials to success"], rows))
    return tables
