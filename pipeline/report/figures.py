"""The report's images: trials to success per configuration, and the paper's learning figures."""

from __future__ import annotations

import shutil
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pipeline import atomic
from pipeline.report.configurations import Configuration, matching
from pipeline.report.markdown import trials_text

# The configurations the paper's learning figures show.
FIGURES = (
    ("Figure 5", "one-pump, parametric", {"demo.name": "one_pump", "model.kind": "parametric"}),
    ("Figure 6", "one-pump, nonparametric",
     {"demo.name": "one_pump", "model.kind": "nonparametric"}),
    ("Figure 7", "two-pump, parametric, no adjustment",
     {"demo.name": "two_pump", "model.kind": "parametric", "adjust.strategy": "none"}),
    ("Figure 8", "two-pump, nonparametric, no adjustment",
     {"demo.name": "two_pump", "model.kind": "nonparametric", "adjust.strategy": "none"}),
    ("Figure 9", "two-pump, parametric, Δθ search",
     {"demo.name": "two_pump", "model.kind": "parametric", "adjust.strategy": "delta_theta"}),
    ("Figure 10", "two-pump, nonparametric, c search",
     {"demo.name": "two_pump", "model.kind": "nonparametric", "adjust.strategy": "c"}),
)


def success_figure(configurations: list[Configuration], path: Path) -> None:
    """Trials to success per configuration, one dot per seed (failures to the right)."""
    height = 1.2 + 0.42 * len(configurations)
    label_inches = 0.065 * max(len(c.label) for c in configurations)  # at 8 pt
    fig = Figure(figsize=(5.0 + label_inches, height), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    top = max(c.max_trials for c in configurations)
    for row, c in enumerate(configurations):
        outcomes = c.outcomes()
        values = sorted(top + 1 if v is None else v for v in outcomes)
        # Seeds with the same trial stack downwards inside the row's band (row ± 0.4).
        step = min(0.08, 0.6 / max(values.count(v) for v in values))
        offsets = {}
        for v in values:
            offsets[v] = offsets.get(v, 0) + 1
            ax.plot(v, row - 0.3 + step * (offsets[v] - 1), "o", ms=4, clip_on=False,
                    color="tab:red" if v > top else "tab:blue")
        middle = c.median()
        if middle is not None:
            ax.plot([middle, middle], [row - 0.4, row + 0.4], color="black", linewidth=1.5)
    ax.set_ylim(-0.5, len(configurations) - 0.5)
    ax.set_yticks(range(len(configurations)), [c.label for c in configurations], fontsize=8)
    ax.set_xticks(range(1, top + 2), [*map(str, range(1, top + 1)), "none"])
    ax.set_xlabel("trial of first success (dots: seeds; bar: median; red: no success)")
    ax.invert_yaxis()
    ax.grid(axis="x", color="0.9")
    atomic.atomic_write(path, lambda handle: fig.savefig(handle, format="png", dpi=110))


def learning_figures(configurations: list[Configuration], folder: Path) -> list[str]:
    """Copy each paper figure's representative learning figure into `folder`; their sections."""
    figures = []
    for name, what, select in FIGURES:
        # One per robot: the first configuration in the paper's order (no adjustment first).
        shown = {}
        for c in matching(configurations, select):
            shown.setdefault(c.choices["robot.name"], c)
        for c in shown.values():
            job = c.representative()
            if job.figure is None:
                continue
            file = f"{name.lower().replace(' ', '')}_{len(figures)}.png"
            shutil.copyfile(job.figure, folder / file)
            figures.append(f"### {name} ({what}): {c.label}, seed {job.seed}, "
                           f"trials to success {trials_text(job.trials_to_success)}\n\n"
                           f"![{name}]({file})")
    return figures
