"""The report's transition targets: each trial's catchable band, its aim and arrival energies.

Energies are normalised (1: upright at rest, 0: hanging at rest). The band is the range of the
task parameter whose arrivals the learner's own catch model brings to balance, and the arrival
energies of its ends; the aim is the energy of the target planned to; "planned" is the arrival
the plan predicts on the learned model, "arrived" the learner's estimate at the plan's end.
"""

from __future__ import annotations

from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pipeline import atomic
from pipeline.report.configurations import Configuration
from pipeline.report.markdown import number_text, table, trials_text
from pipeline.report.tables import PARAMETER_SYMBOLS


def aimed_trials(job_trials: list[dict]) -> list[dict]:
    """The trials planned to a target with a known aim (not the imitation, not skipped)."""
    return [t for t in job_trials if t.get("aim_energy") is not None
            and t.get("arrival_energy") is not None]


def band_text(trial: dict) -> str:
    """The band as `c -0.45..+0.15 (e 0.975-1.039)`; "demonstrated" without one."""
    if trial.get("band_parameter") is None:
        return "demonstrated"
    symbol = PARAMETER_SYMBOLS.get(trial["band_parameter"], trial["band_parameter"])
    return (f"{symbol} {trial['band_low']:+.2f}..{trial['band_high']:+.2f} "
            f"(e {trial['band_energy_low']:.3f}-{trial['band_energy_high']:.3f})")


def arrival_tables(configurations: list[Configuration]) -> list[str]:
    """Per configuration with planned targets, its median job's trials: the band, the target,
    the aimed, planned and arrived energies."""
    tables = []
    for c in configurations:
        job = c.representative()
        trials = aimed_trials(job.summary["trials"])
        if not trials:
            continue
        rows = [[str(t["trial"]), band_text(t), number_text(t.get("c"), 3),
                 number_text(t.get("delta_theta"), 3), number_text(t["aim_energy"], 3),
                 number_text(t["planned_energy"], 3), number_text(t["arrival_energy"], 3),
                 t["outcome"], f"{t['max_height']:.2f}"] for t in trials]
        tables.append(f"{c.label}, seed {job.seed} (the median job, trials to success "
                      f"{trials_text(job.trials_to_success)}):\n\n" + table(
                          ["trial", "catchable band", "c", "Δθ", "aim e", "planned e",
                           "arrived e", "outcome", "highest point"], rows))
    return tables


def arrival_figure(configurations: list[Configuration], path: Path) -> bool:
    """Arrived against planned energy of every aimed trial of every job (left), and arrived
    energy per trial (right), the median band shaded; False (no file) if no trial aimed."""
    trials = [t for c in configurations for job in c.jobs
              for t in aimed_trials(job.summary["trials"])]
    if not trials:
        return False
    fig = Figure(figsize=(9.0, 4.0), layout="constrained")
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2, sharey=True)
    banded = [t for t in trials if t.get("band_energy_low") is not None]
    for ax in (left, right):
        if banded:
            low = sorted(t["band_energy_low"] for t in banded)[len(banded) // 2]
            high = sorted(t["band_energy_high"] for t in banded)[len(banded) // 2]
            ax.axhspan(low, high, color="tab:green", alpha=0.15, linewidth=0,
                       label="catchable band (median)")
        ax.grid(color="0.9")
    for caught, colour, label in ((True, "tab:blue", "success"),
                                  (False, "tab:red", "failure")):
        shown = [t for t in trials if t["success"] == caught]
        left.plot([t["planned_energy"] for t in shown], [t["arrival_energy"] for t in shown],
                  "o", ms=3, color=colour, alpha=0.6, label=label)
        # Dots of one trial spread sideways by their order, so that equal energies show.
        right.plot([t["trial"] + 0.03 * (i % 9 - 4) for i, t in enumerate(shown)],
                   [t["arrival_energy"] for t in shown], "o", ms=3, color=colour, alpha=0.6)
    planned = sorted(t["planned_energy"] for t in trials)
    # The middle 96 % of the plans: a plan the solver left far short would squeeze the rest.
    left.set_xlim(planned[len(planned) // 50] - 0.03, planned[-1 - len(planned) // 50] + 0.03)
    left.axline((1.0, 1.0), slope=1.0, color="0.4", linewidth=0.8, linestyle="--")
    left.set_xlabel("planned arrival energy (learned model)")
    left.set_ylabel("arrived energy (learner's estimate)")
    left.legend(fontsize=8, loc="lower right")
    right.set_xlabel("trial")
    right.set_xticks(sorted({t["trial"] for t in trials}))
    left.set_ylim(max(0.0, min(t["arrival_energy"] for t in trials) - 0.05),
                  min(1.6, max(t["arrival_energy"] for t in trials) + 0.05))
    atomic.atomic_write(path, lambda handle: fig.savefig(handle, format="png", dpi=110))
    return True
