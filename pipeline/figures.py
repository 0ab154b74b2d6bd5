"""Figures and DVC plot data of a job, in the style of the paper's Figures 5-10.

Atkeson & Schaal (1997), Figures 5-10 ("The hand and pendulum motion during robot learning from
demonstration"): two stacked panels against time, hand position on top and pendulum angle below,
the human demonstration dotted, the robot's imitation (trial 1) dashed and each later trial a
solid line. `write_figures` draws that figure for a job (`figures/learning.png`) and one detail
figure per trial (`trials/K/trial.png`: demonstration, adjusted target, plan, actual and
estimated motion). `write_plot_data` writes the same data as CSV files for `dvc plots`.

Matplotlib is used through `matplotlib.figure.Figure` with the Agg canvas only (no pyplot, no
global backend switch). It is imported inside the functions: it is slow to import, and an entry
point that imports this module (`pipeline.job`) must not pay for it before anything is drawn.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from pipeline import atomic, io
from pipeline.config import job_name
from pipeline.steps import layout
from pipeline.steps.skip import trials_that_ran
from stages.vocabulary import FRAME_DT, THETA, X

DEMO_STYLE = {"color": "black", "linestyle": ":", "linewidth": 1.8, "zorder": 4}
IMITATION_STYLE = {"color": "0.35", "linestyle": "--", "linewidth": 1.6, "zorder": 3}
TRIAL_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
                "tab:pink", "tab:olive", "tab:cyan")
REFERENCE_STYLE = {"color": "0.6", "linewidth": 0.8, "linestyle": "-", "zorder": 0}
DPI = 120


def _summary(job: Path) -> dict:
    """The job's summary.json, or an empty summary if it is not written yet."""
    path = Path(job) / layout.SUMMARY
    return io.read_json(path) if path.exists() else {"config": {}, "trials": []}


def _workspace(summary: dict) -> float | None:
    """The hand's workspace half-width from the summary's config, if present."""
    try:
        return float(summary["config"]["robot"]["hand"]["workspace_m"])
    except (KeyError, TypeError, ValueError):
        return None


def _outcome(job: Path, k: int) -> str:
    """The outcome of trial k from its evaluation.json ("?" if unknown)."""
    path = Path(job) / layout.evaluation(k)
    return str(io.read_json(path).get("outcome", "?")) if path.exists() else "?"


def _save(fig, path: Path) -> None:
    """Save a figure as PNG atomically: a temporary file in the same folder, then rename."""
    atomic.atomic_write(path, lambda handle: fig.savefig(handle, format="png", dpi=DPI))


def _range(arrays: list[np.ndarray]) -> tuple[float, float]:
    """The smallest and largest value over several arrays."""
    return (float(min(np.min(a) for a in arrays)), float(max(np.max(a) for a in arrays)))


def _job_name(job: Path, summary: dict) -> str:
    """The job's name from its config choices (`pipeline.config.job_name`), else the folder's."""
    try:
        return job_name(summary["config"])
    except (KeyError, TypeError):
        return Path(job).name


def _new_figure(size: tuple[float, float]):
    """A two-panel figure (hand position on top, angle below) sharing the time axis."""
    # matplotlib (0.35 s) loads where a figure is drawn: not in a job skipped as finished.
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    ax_x, ax_theta = fig.subplots(2, 1, sharex=True)
    ax_x.set_ylabel("hand position x (m)")
    ax_theta.set_ylabel("pendulum angle θ (rad)")
    ax_theta.set_xlabel("time (s)")
    return fig, ax_x, ax_theta


def _angle_levels(theta_min: float, theta_max: float) -> list[tuple[float, str]]:
    """Upright (2 pi n) and hanging ((2n+1) pi) angles: 0 and -pi, plus any the data reach."""
    low = min(-math.pi, theta_min - 0.5)  # a level within 0.5 rad of the data is drawn
    high = max(0.0, theta_max + 0.5)
    levels = []
    for n in range(math.ceil(low / math.pi), math.floor(high / math.pi) + 1):
        levels.append((n * math.pi, "upright" if n % 2 == 0 else "hanging"))
    return levels


def _reference_lines(ax_x, ax_theta, workspace: float | None, theta_range: tuple[float, float]
                     ) -> None:
    """Horizontal guides: upright and hanging angles (unwrapped), the workspace limits."""
    from matplotlib.transforms import blended_transform_factory  # as `_new_figure`'s

    text = blended_transform_factory(ax_theta.transAxes, ax_theta.transData)
    for level, label in _angle_levels(*theta_range):
        ax_theta.axhline(level, **REFERENCE_STYLE)
        ax_theta.text(0.995, level, f"{label} ", transform=text, ha="right", va="bottom",
                      fontsize=8, color="0.4")
    if workspace is not None:
        text = blended_transform_factory(ax_x.transAxes, ax_x.transData)
        for level in (-workspace, workspace):
            ax_x.axhline(level, color="0.6", linewidth=0.8, linestyle="-.", zorder=0)
        ax_x.text(0.995, workspace, "workspace limit ", transform=text, ha="right",
                  va="top", fontsize=8, color="0.4")


def write_figures(job: Path, trials: list[int]) -> list[Path]:
    """Write figures/learning.png (paper Figs. 5-10) and trials/K/trial.png; return the paths."""
    job = Path(job)
    summary = _summary(job)
    workspace = _workspace(summary)
    demo = io.load_demonstration(job / layout.DEMONSTRATION)
    ran = trials_that_ran(job, trials)
    written = [_learning_figure(job, ran, demo, workspace, _job_name(job, summary))]
    written += [_trial_figure(job, k, demo, workspace) for k in ran]
    return written


def _learning_figure(job: Path, ran: list[int], demo, workspace: float | None,
                     name: str) -> Path:
    """The learning figure: demonstration dotted, imitation dashed, later trials solid."""
    fig, ax_x, ax_theta = _new_figure((10.0, 6.5))
    ax_x.plot(demo.t, demo.states[:, X], label="demonstration", **DEMO_STYLE)
    ax_theta.plot(demo.t, demo.states[:, THETA], **DEMO_STYLE)
    theta = [demo.states[:, THETA]]
    later = 0
    for k in ran:
        record = io.load_record(job / layout.record(k))
        kind = str(io.load_plan(job / layout.plan(k)).kind)
        label = f"trial {k} ({_outcome(job, k)})"
        if kind == "imitation":
            style = dict(IMITATION_STYLE)
        else:
            style = {"color": TRIAL_COLORS[later % len(TRIAL_COLORS)], "linestyle": "-",
                     "linewidth": 1.3}
            later += 1
        ax_x.plot(record.t, record.true_states[:, X], label=label, **style)
        ax_theta.plot(record.t, record.true_states[:, THETA], **style)
        theta.append(record.true_states[:, THETA])
    _reference_lines(ax_x, ax_theta, workspace, _range(theta))
    ax_x.set_title(f"{name}: hand and pendulum motion over the trials")
    ax_x.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    ax_theta.set_xlim(left=0.0)
    path = job / layout.LEARNING_FIGURE
    _save(fig, path)
    return path


def _trial_figure(job: Path, k: int, demo, workspace: float | None) -> Path:
    """One trial: demonstration, adjusted target, plan, actual and estimated theta and x."""
    record = io.load_record(job / layout.record(k))
    plan = io.load_plan(job / layout.plan(k))
    evaluation = io.read_json(job / layout.evaluation(k))
    fig, ax_x, ax_theta = _new_figure((9.0, 6.0))
    plan_t = np.arange(len(plan.states)) * FRAME_DT
    target_t = np.arange(len(plan.target.states)) * FRAME_DT
    series = [
        (demo.t, demo.states, "demonstration", DEMO_STYLE),
        (target_t, plan.target.states, "target (adjusted)",
         {"color": "tab:green", "linewidth": 0.9}),
        (plan_t, plan.states, "planned" if plan.kind == "planned" else f"planned ({plan.kind})",
         {"color": "tab:orange", "linestyle": "--", "linewidth": 1.6}),
        (record.t, record.estimated, "estimated", {"color": "tab:purple", "linewidth": 1.0,
                                                   "alpha": 0.4}),
        (record.t, record.true_states, "actual", {"color": "tab:blue", "linewidth": 1.5}),
    ]
    for t, states, label, style in series:
        ax_x.plot(t, states[:, X], label=label, **style)
        ax_theta.plot(t, states[:, THETA], **style)
    if record.switch_frame >= 0:
        t_switch = float(record.t[record.switch_frame])
        for ax in (ax_x, ax_theta):
            ax.axvline(t_switch, color="tab:red", linewidth=1.0, linestyle="-.",
                       label="switch to balance" if ax is ax_x else None)
    limit = np.asarray(record.at_limit, dtype=bool)
    if limit.any():
        ax_x.fill_between(record.t, 0, 1, where=limit, transform=ax_x.get_xaxis_transform(),
                          color="tab:red", alpha=0.12, linewidth=0, label="hand at limit")
    _reference_lines(ax_x, ax_theta, workspace, _range([s[:, THETA] for _, s, _, _ in series]))
    height = evaluation.get("max_height")
    title = (f"trial {k} ({plan.kind}): {evaluation.get('outcome', '?')}"
             + (f", max height {height:.2f}" if isinstance(height, float) else "")
             + f", Δθ = {plan.target.delta_theta:g}, c = {plan.target.c:g}"
             + f", Δω = {plan.target.terminal_velocity:g}")
    ax_x.set_title(title)
    ax_x.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    ax_theta.set_xlim(left=0.0)
    path = job / layout.trial_figure(k)
    _save(fig, path)
    return path


def _cell(value: object) -> str:
    """A CSV cell: numbers as `io.printed` gives them, booleans as 0/1, None as empty."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return str(int(value))
    return str(io.printed(value))


def _csv(header: list[str], rows: list[list]) -> str:
    """CSV text from a header and rows of cells."""
    lines = [",".join(header)] + [",".join(_cell(v) for v in row) for row in rows]
    return "\n".join(lines) + "\n"


def write_plot_data(job: Path, trials: list[int]) -> None:
    """Write DVC plot files: plots/learning.csv and wide plots/theta.csv, plots/x.csv at 60 Hz."""
    job = Path(job)
    summary = _summary(job)
    wanted = set(trials)
    columns = ["trial", "max_height", "cost", "alpha1", "alpha2", "delta_theta", "c",
               "terminal_velocity"]
    rows = [[t.get(c) for c in columns] for t in summary["trials"] if t["trial"] in wanted]
    atomic.write_text(job / layout.plot("learning"), _csv(columns, rows))

    demo = io.load_demonstration(job / layout.DEMONSTRATION)
    series = {"demo": (demo.t, demo.states)}
    for k in trials_that_ran(job, trials):
        record = io.load_record(job / layout.record(k))
        series[f"trial_{k}"] = (record.t, record.true_states)
    t_end = max(float(t[-1]) for t, _ in series.values())
    grid = np.arange(int(round(t_end / FRAME_DT)) + 1) * FRAME_DT
    for name, index in (("theta", THETA), ("x", X)):
        # np.interp holds the last value past a series' end: DVC needs every cell filled.
        values = [np.interp(grid, t, states[:, index]) for t, states in series.values()]
        table = np.column_stack([grid, *values])
        lines = [",".join(["t", *series])]
        lines += [",".join(io.printed_fixed(v) for v in row) for row in table]
        atomic.write_text(job / layout.plot(name), "\n".join(lines) + "\n")


__all__ = ["write_figures", "write_plot_data"]
