"""The work function of one job: a validated config and a job directory in, results out.

Kept apart from the thin `@hydra.main` entry point (`pipeline.run`) so tests and tools call it
directly. Outputs are built in a staging folder and moved into place only when complete, so a
failed or interrupted job (SIGINT, SIGTERM) leaves nothing half-written. The tracking store is
checked before any trial runs (an unreachable server stops the job in seconds), and a job whose
config already has a FINISHED MLflow parent run from the same code is skipped
(`tracking.skip_finished`; `pipeline.project.code_digest`). MLflow runs are written only after
the trials, so a job interrupted mid-trial leaves no run at all; one interrupted while logging
leaves its runs KILLED.
"""

from __future__ import annotations

from pathlib import Path

from pipeline import figures, io
from pipeline.config import Config, TrackingConfig
from pipeline.errors import interruptible
from pipeline.project import PROJECT_ROOT, code_digest
from pipeline.steps.sequence import run_trials


def tracking_uri(tracking: TrackingConfig) -> tuple[str, str | None]:
    """The MLflow tracking URI and artifact root for these tracking settings."""
    from pipeline.tracking import default_store  # MLflow's import costs seconds: only if tracked

    if tracking.uri:
        return tracking.uri, None
    return default_store(PROJECT_ROOT)


def open_store(config: Config) -> str | None:
    """Check (server) or create the tracking store; a skip line if this config already finished."""
    if not config.tracking.enabled:
        return None
    from pipeline import tracking  # MLflow's import costs seconds: only if tracked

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
    summary = io.read_json(job / "summary.json")
    ran = [t["trial"] for t in summary["trials"]]
    figures.write_figures(job, ran)
    figures.write_plot_data(job, ran)
    if not config.tracking.enabled:
        return
    from pipeline import tracking  # MLflow's and Rerun's imports cost seconds: only if tracked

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
        # Hydra's own files (.hydra/, run.log) are already in job_dir: merge, do not replace.
        with io.replaced_folder(job_dir, whole=False) as staging:
            summary = run_trials(config, staging)
            report(config, staging, config.trials.max, job_dir)
    return summary
