"""Finished jobs read for the report: from job folders or from an MLflow experiment."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from pipeline import io
from pipeline.project import PROJECT_ROOT
from pipeline.steps import layout
from pipeline.tracking.params import flatten
from pipeline.tracking.store import default_store, sqlite_path
from stages.errors import InputError


@dataclass
class Job:
    """One finished job: its summary.json and its learning figure, if any."""

    summary: dict
    figure: Path | None
    flat: dict = field(init=False)

    def __post_init__(self) -> None:
        """Flatten the config once (dot keys, as MLflow params) for grouping and selection."""
        self.flat = dict(flatten(self.summary["config"]))

    @property
    def seed(self) -> int:
        """The job's seed."""
        return int(self.summary["config"]["seed"])

    @property
    def trials_to_success(self) -> int | None:
        """The trial that succeeded, None if none did."""
        return self.summary.get("trials_to_success")

    def trial(self, k: int) -> dict | None:
        """Trial k's entry of the summary, None if it did not run."""
        return next((t for t in self.summary["trials"] if t["trial"] == k), None)


def job_at(folder: Path) -> Job:
    """The finished job in `folder` (its summary.json and figures/learning.png)."""
    path = Path(folder) / layout.SUMMARY
    try:
        summary = io.read_json(path)
    except (OSError, ValueError) as error:
        raise InputError(f"{path}: not a readable summary.json ({error})") from None
    if not isinstance(summary, dict) or "config" not in summary or "trials" not in summary:
        raise InputError(f"{path}: not a job summary (expected keys config and trials)")
    figure = path.parent / layout.LEARNING_FIGURE
    return Job(summary, figure if figure.exists() else None)


def jobs_from_folder(folder: Path) -> list[Job]:
    """Every finished job below `folder` (a `summary.json`; staging folders are skipped)."""
    return [job_at(path.parent) for path in sorted(Path(folder).rglob(layout.SUMMARY))
            if not any(part.startswith(".") for part in path.relative_to(folder).parts)]


def jobs_from_mlflow(experiment: str, uri: str, download_to: Path) -> list[Job]:
    """Every FINISHED parent run of an MLflow experiment, its artifacts downloaded."""
    # MLflow takes 1.4 s to import, and a report of job folders never needs it.
    from mlflow import MlflowClient
    from mlflow.artifacts import download_artifacts

    store = sqlite_path(uri)
    if store is not None and not store.exists():  # MLflow would create an empty store
        raise InputError(f"{experiment}: neither a folder nor an MLflow experiment (no MLflow "
                         f"store at {store})")
    os.environ.setdefault("MLFLOW_ENABLE_ARTIFACTS_PROGRESS_BAR", "false")  # a bar per file
    client = MlflowClient(tracking_uri=uri)
    found = client.get_experiment_by_name(experiment)
    if found is None or found.lifecycle_stage != "active":
        raise InputError(f"{experiment}: neither a folder nor an MLflow experiment in {uri}")
    # Oldest first: where a config and seed ran twice, the newest run wins (see `group`).
    runs = client.search_runs([found.experiment_id], "attributes.status = 'FINISHED'",
                              max_results=50000, order_by=["attributes.start_time ASC"])
    jobs = []
    for run in runs:
        if "mlflow.parentRunId" in run.data.tags:
            continue
        target = download_to / run.info.run_id
        target.mkdir(parents=True)
        try:
            summary_path = Path(download_artifacts(run_id=run.info.run_id,
                                                   artifact_path=layout.SUMMARY,
                                                   dst_path=str(target), tracking_uri=uri))
        except Exception:  # noqa: BLE001 - a run without its summary is not a finished job
            continue
        try:
            figure = Path(download_artifacts(run_id=run.info.run_id,
                                             artifact_path=layout.LEARNING_FIGURE,
                                             dst_path=str(target), tracking_uri=uri))
        except Exception:  # noqa: BLE001 - the figure is optional
            figure = None
        jobs.append(Job(io.read_json(summary_path), figure))
    return jobs


def load_jobs(source: str, uri: str | None, download_to: Path) -> list[Job]:
    """The jobs of SOURCE: a folder, else an MLflow experiment of that name."""
    folder = Path(source)
    if folder.is_dir():
        jobs = jobs_from_folder(folder)
        where = f"{folder}: no summary.json below it (expected job folders)"
    else:
        if uri is None:
            uri = default_store(PROJECT_ROOT)[0]
        jobs = jobs_from_mlflow(source, uri, download_to)
        where = f"{source}: MLflow experiment in {uri} has no finished job runs"
    if not jobs:
        raise InputError(where)
    return jobs
