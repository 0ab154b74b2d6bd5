"""The work function of one job: a validated config and a job directory in, results out.

Kept apart from the thin `@hydra.main` entry point (`pipeline.run`) so tests and tools call it
directly. Outputs are built in a staging folder and moved into place only when complete, so a
failed job leaves nothing half-written.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from pipeline.config import PROJECT_ROOT, Config
from pipeline.steps import run_trials


def tracking_uri(config: Config) -> tuple[str, str | None]:
    """The MLflow tracking URI and artifact root for this config."""
    from pipeline.tracking import default_store

    if config.tracking.uri:
        return config.tracking.uri, None
    return default_store(PROJECT_ROOT)


def report(config: Config, job: Path, n_trials: int) -> None:
    """Figures, DVC plot data, Rerun recordings and MLflow runs of a finished job."""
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
    uri, artifacts = tracking_uri(config)
    tracking.ensure_store(uri, config.tracking.experiment, artifacts)
    tracking.log_job(summary, job, uri, config.tracking.experiment, rrd)


def run_job(config: Config, job_dir: Path) -> dict:
    """Run the whole learning experiment of one config into `job_dir`; return the summary."""
    job_dir = Path(job_dir)
    job_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(dir=job_dir.parent, prefix=f".{job_dir.name}.staging."))
    try:
        summary = run_trials(config, staging)
        report(config, staging, config.trials.max)
        for item in staging.iterdir():
            target = job_dir / item.name
            if target.is_dir():
                shutil.rmtree(target)
            job_dir.mkdir(parents=True, exist_ok=True)
            item.replace(target)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return summary

