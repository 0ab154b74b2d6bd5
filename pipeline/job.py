"""The work function of one job: a validated config and a job directory in, results out.

Kept apart from the thin `@hydra.main` entry point (`pipeline.run`) so tests and tools call it
directly. Outputs are built in a staging folder and moved into place only when complete, so a
failed or interrupted job (SIGINT, SIGTERM) leaves nothing half-written. The tracking store is
checked before any trial runs (an unreachable server stops the job in seconds), and a job whose
config already has a FINISHED MLflow parent run from the same code is skipped
(`tracking.skip_finished`; `pipeline.config.code_digest`). MLflow
runs are written only after the trials, so a job interrupted mid-trial leaves no run at all; one
interrupted while logging leaves its runs KILLED.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from pipeline.config import PROJECT_ROOT, Config, TrackingConfig, code_digest
from pipeline.errors import interruptible, signals_deferred
from pipeline.steps import run_trials


def tracking_uri(tracking: TrackingConfig) -> tuple[str, str | None]:
    """The MLflow tracking URI and artifact root for these tracking settings."""
    from pipeline.tracking import default_store

    if tracking.uri:
        return tracking.uri, None
    return default_store(PROJECT_ROOT)


def open_store(config: Config) -> str | None:
    """Check (server) or create the tracking store; a skip line if this config already finished."""
    if not config.tracking.enabled:
        return None
    from pipeline import tracking

    uri, artifacts = tracking_uri(config.tracking)
    tracking.ensure_store(uri, config.tracking.experiment, artifacts)
    if not config.tracking.skip_finished:
        return None
    run = tracking.finished_run(uri, config.tracking.experiment, config.digest(), code_digest())
    if run is None:
        return None
    return (f"skip {config.job_name()}: config {config.digest()} already FINISHED with this code "
            f"in experiment "
            f"{config.tracking.experiment!r} ({tracking.run_location(run, uri)})")


def report(config: Config, job: Path, n_trials: int, job_dir: Path | None = None) -> None:
    """Figures, DVC plot data, Rerun recordings and MLflow runs of a finished job.

    The MLflow runs are skipped, with one line saying where the earlier ones are, when this
    config already finished (the DVC `report` stage re-runs on every `dvc repro`).
    """
    from pipeline import figures
    from pipeline.io import read_json

    summary = read_json(job / "summary.json")
    ran = [t["trial"] for t in summary["trials"]]
    figures.write_figures(job, ran)
    figures.write_plot_data(job, ran)
    if not config.tracking.enabled:
        return
    from pipeline import tracking

    rrd = tracking.write_recordings(job, ran) if config.tracking.rerun else None
    skip = open_store(config)  # again: the server may have gone since the trials started
    if skip:
        print(skip)
        return
    uri, _ = tracking_uri(config.tracking)
    tracking.log_job(summary, job, uri, config.tracking.experiment, rrd, job_dir)


def run_job(config: Config, job_dir: Path) -> dict | None:
    """Run the whole learning experiment of one config into `job_dir`; return the summary.

    Returns None, after printing one line, when the config already finished (see `open_store`).
    """
    job_dir = Path(job_dir)
    with interruptible():
        skip = open_store(config)
        if skip:
            print(skip)
            return None
        job_dir.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(dir=job_dir.parent, prefix=f".{job_dir.name}.staging."))
        try:
            summary = run_trials(config, staging)
            report(config, staging, config.trials.max, job_dir)
            with signals_deferred():
                _move_into_place(staging, job_dir)
        finally:
            with signals_deferred():  # a second Ctrl-C must not cut the clean-up short
                shutil.rmtree(staging, ignore_errors=True)
    return summary


def _move_into_place(staging: Path, job_dir: Path) -> None:
    """Move every item of the staging folder into `job_dir`, replacing what is there."""
    job_dir.mkdir(parents=True, exist_ok=True)
    for item in staging.iterdir():
        target = job_dir / item.name
        if target.is_dir():
            shutil.rmtree(target)
        item.replace(target)
