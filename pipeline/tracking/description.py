"""The MLflow run descriptions (Markdown): the outcome, how to open the recording, the times."""

from __future__ import annotations

from pathlib import Path

from pipeline.config import job_name
from pipeline.steps import layout
from pipeline.tracking.names import trial_title

HEIGHT_SCALE = "0 hanging, 1 upright"


def _verdict(summary: dict) -> str:
    """'Swung up and balanced on trial 2 of at most 8', or the best a failed job reached."""
    most = summary["config"]["trials"]["max"]
    if summary.get("trials_to_success") is not None:
        return f"Swung up and balanced on trial {summary['trials_to_success']} of at most {most}"
    best = max(summary["trials"], key=lambda t: t["max_height"], default=None)
    if best is None:
        return f"No trial ran (at most {most})"
    return (f"No success in {len(summary['trials'])} trials; highest point "
            f"{best['max_height']:.2f} on trial {best['trial']} ({HEIGHT_SCALE})")


def _open_line(rrd: Path, what: str) -> str:
    """How to open a recording: from the job folder, or from the run's artifact."""
    return (f"Open {what} in the Rerun viewer: `rerun {rrd}` (or download this run's artifact "
            f"`{rrd.name}` and run `rerun {rrd.name}`).")


def job_description(summary: dict, job_dir: Path, recorded: bool, timed: bool) -> str:
    """The parent run's description: the verdict, each trial in a line, the recording, times."""
    lines = [f"**{_verdict(summary)}**: {job_name(summary['config'])}.", "",
             "| trial | kind | outcome | highest point |", "|---|---|---|---|"]
    lines += [f"| {t['trial']} | {t['kind']} | {t['outcome']} | "
              f"{t['max_height']:.2f} |" for t in summary["trials"]]
    if recorded:
        lines += ["", _open_line(Path(job_dir) / layout.RECORDING, "every trial (a tab each)")]
    lines += ["", "Times: this run spans the job, from its first step to the end of its logging; "
                 "each trial's run spans the wall-clock time the job spent on that trial."
                 if timed else
                 "Times: the job's steps ran as DVC stages, which keep no wall-clock times, so "
                 "the runs' times are those of their logging."]
    return "\n".join(lines)


def trial_description(trial: dict, job_dir: Path, recorded: bool, timed: bool) -> str:
    """A trial run's description: its title and highest point, its recording, its times."""
    k = trial["trial"]
    lines = [f"**{trial_title(trial)}**: highest point {trial['max_height']:.2f} "
             f"({HEIGHT_SCALE}), balanced {trial.get('balanced_s') or 0:.1f} s."]
    if recorded:
        lines.append(_open_line(Path(job_dir) / layout.trial_recording(k), "this trial"))
    lines.append("Times: the wall-clock time the job spent on this trial (fit, plan, execute, "
                 "evaluate), not the simulated time." if timed else
                 "Times: those of the logging; the trial ran as a DVC stage, which keeps no "
                 "wall-clock times.")
    return "\n\n".join(lines)
