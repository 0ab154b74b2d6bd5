"""The work function of one job: a validated config and a job directory in, results out.

Kept apart from the thin `@hydra.main` entry point (`pipeline.run`) so tests and tools call it
directly. Outputs are built in a staging folder and moved into place only when complete, so a
failed or interrupted job (SIGINT, SIGTERM) leaves nothing half-written. With tracking on, a
worker process (`pipeline.tracking.worker`) imports MLflow and Rerun and checks the store while
the trials run; a server is first checked for an answer here, before any trial, so an
unreachable one stops the job in seconds. A job whose config already has a FINISHED MLflow
parent run from the same code is skipped (`tracking.skip_finished`;
`pipeline.project.code_digest`) as soon as the worker knows it. MLflow runs are written only
after the trials, so a job interrupted mid-trial leaves no run at all; one interrupted while
logging leaves its runs KILLED.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path

from pipeline import figures, io
from pipeline.config import Config
from pipeline.errors import interruptible
from pipeline.steps.sequence import run_trials
from pipeline.tracking.store import check_server
from pipeline.tracking.worker import InProcessTracking, Skipped, TrackingWorker, tracking_uri

Tracking = TrackingWorker | InProcessTracking


@contextlib.contextmanager
def tracking_worker(config: Config, overlap: bool = True) -> Iterator[Tracking | None]:
    """The config's tracking (None: not tracked): with `overlap` a worker process, started now
    and stopped at the end, else in this process (a sweep's jobs: see InProcessTracking)."""
    if not config.tracking.enabled:
        yield None
        return
    check_server(tracking_uri(config.tracking)[0])
    if not overlap:
        yield InProcessTracking(config)
        return
    with TrackingWorker(config) as worker:
        yield worker


def report(job: Path, job_dir: Path | None = None, worker: Tracking | None = None) -> None:
    """Figures, DVC plot data, and with a tracking worker the Rerun recordings and MLflow runs
    of a finished job (in `job`, ending up at `job_dir`).

    Raises Skipped, after the figures, when this config already finished.
    """
    summary = io.read_json(job / "summary.json")
    ran = [t["trial"] for t in summary["trials"]]
    figures.write_figures(job, ran)
    figures.write_plot_data(job, ran)
    if worker is not None:
        worker.log(job, ran, job_dir or job)


def run_job(config: Config, job_dir: Path, overlap_tracking: bool = True) -> dict | None:
    """Run the whole learning experiment of one config into `job_dir`; return the summary.

    Returns None, after printing one line, when the config already finished. With
    `overlap_tracking` MLflow is imported and the store opened by a worker process while the
    trials run (one job in its own process), else in this process (a sweep's job).
    """
    job_dir = Path(job_dir)
    with interruptible():
        try:
            with tracking_worker(config, overlap_tracking) as worker:
                poll = worker.poll if worker else None
                if poll:
                    poll()  # a verdict known already (in this process) skips before any step
                # Hydra's own files (.hydra/, run.log) are in job_dir: merge, do not replace.
                with io.replaced_folder(job_dir, whole=False) as staging:
                    summary = run_trials(config, staging, poll)
                    report(staging, job_dir, worker)
        except Skipped as skip:
            print(skip.line)
            return None
    return summary
