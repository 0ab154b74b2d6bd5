"""The report as a whole: report.md with its images, built in a staging folder.

The report has trials to success per configuration over the seeds run (median and range), with
a figure; the paper's claims (Atkeson & Schaal 1997, §6.1-6.3, Table 1, Figures 5-10) beside
ours, the difference stated; the Table 1 analogue (a1, a2, Δθ per trial) of the parametric
two-pump runs with Δθ search; and the learning figures (Figures 5-10) of one representative job
per configuration the paper shows: the seed whose trials to success is the configuration's
median.
"""

from __future__ import annotations

from datetime import date
from pathlib import Path

from pipeline import atomic
from pipeline.project import project_commit
from pipeline.report.arrivals import arrival_figure, arrival_tables
from pipeline.report.claims import claims_table
from pipeline.report.configurations import Configuration, group
from pipeline.report.figures import learning_figures, success_figure
from pipeline.report.jobs import Job
from pipeline.report.markdown import counted
from pipeline.report.tables import choice_tables, success_table, table_1, variants_text


def write_report(jobs: list[Job], out: Path, source: str, stamped: bool = True) -> Path:
    """Write report.md and its images into `out` (replacing it whole); return report.md.

    `stamped` adds the date and the commit; a DVC output leaves them out, since they would
    change its hash on every run.
    """
    configurations = group(jobs)
    with atomic.replaced_folder(out) as staging:
        _write_contents(configurations, staging, source, len(jobs), stamped)
    return Path(out) / "report.md"


def _write_contents(configurations: list[Configuration], folder: Path, source: str,
                    n_jobs: int, stamped: bool) -> None:
    """The report's Markdown and images in `folder`."""
    success_figure(configurations, folder / "trials_to_success.png")
    stamp = (f" Written {date.today().isoformat()} at commit {project_commit() or 'unknown'}."
             if stamped else "")
    parts = [
        "# Robot learning from demonstration: our runs beside Atkeson & Schaal (1997)",
        f"Source: `{source}`, {counted(n_jobs, 'job')} in "
        f"{counted(len(configurations), 'configuration')}.{stamp}",
        "## Trials to success",
        "The trial on which the pendulum was first swung up and balanced, over the seeds run. "
        "The median counts a seed that never succeeded as later than any trial.",
        success_table(configurations),
        *variants_text(configurations),
        "![Trials to success per configuration](trials_to_success.png)",
        "## The paper's results beside ours",
        claims_table(configurations),
    ]
    tables = table_1(configurations)
    if tables:
        parts.append("## Table 1: model parameters and shifts of the final position")
        parts.append("The paper's Table 1 is one run (parametric, two-pump, Δθ search from "
                     "trial 4, success on trial 5); ours is the job of the median seed.")
        parts += tables
    arrivals = arrival_tables(configurations)
    if arrivals:
        parts.append("## The transition target: where each trial aimed, where it arrived")
        parts.append("Each planned trial aims at a target inside the band of arrivals its own "
                     "catch model brings to balance (`planner.arrival`): the band of the task "
                     "parameter and its arrival energies (normalised: 1 upright at rest), the "
                     "target's c and Δθ, the energy aimed at, the arrival the plan predicts "
                     "on the learned model and the one the learner then estimated.")
        if arrival_figure(configurations, folder / "arrivals.png"):
            parts.append("![Arrived against planned energy, and per trial](arrivals.png)")
        parts += arrivals
    choices = choice_tables(configurations)
    if choices:
        parts.append("## adjust=auto: the task parameter chosen")
        parts.append("Once learning stalls, the failed trial is planned again with each task "
                     "parameter moved as its search would move it; the score is the cosine "
                     "between the move's predicted effect on the executed trajectory (the "
                     "change of the plan, plus the change of the arm's following error with "
                     "the plan's hand demand) and the correction the execution asks for "
                     "(Eq. 6 metric; 1: a multiple of the move cancels the deviation). Δθ: "
                     "angle at the transition (rad), Δω: its angular velocity (rad/s), c: the "
                     "pace of the demonstration.")
        parts += choices
    figures = learning_figures(configurations, folder)
    if figures:
        parts.append("## Learning figures (style of the paper's Figures 5-10)")
        parts.append("Hand position (top) and pendulum angle (bottom) against time: the "
                     "demonstration dotted, the imitation (trial 1) dashed, each later trial "
                     "solid. One job per configuration: the seed of median trials to success.")
        parts += figures
    atomic.write_text(folder / "report.md", "\n\n".join(parts) + "\n")
