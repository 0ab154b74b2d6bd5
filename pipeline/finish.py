"""A finished job's figures and DVC plot data, and its tracking: the worker that opens the
MLflow store while the trials run (or the in-process logging of a sweep's job), which then
writes the Rerun recordings and logs the runs. Shared by a job (`pipeline.job`) and DVC's
report stage, which runs no step."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path

from pipeline import figures, io
from pipeline.config import Config
from pipeline.steps import layout
from pipeline.tracking.store import check_server
from pipeline.tracking.worker import InProcessTracking, TrackingWorker, tracking_uri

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
    summary = io.read_json(job / layout.SUMMARY)
    ran = [t["trial"] for t in summary["trials"]]
    figures.write_figures(job, ran)
    figures.write_plot_data(job, ran)
    if worker is not None:
        worker.log(job, ran, job_dir or job)
