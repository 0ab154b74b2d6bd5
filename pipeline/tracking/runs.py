"""A finished job logged as MLflow runs: one parent run per job, one nested run per trial.

The parent run holds tags for the user's choices, the flattened config as params, the job's
verdict and per-trial learning curves as metrics, and the summary and learning figure as
artifacts; each trial's nested run holds its summary numbers as metrics and its files as
artifacts. A run interrupted by an exception ends FAILED, by SIGINT/SIGTERM
(`pipeline.errors.Interrupted`) KILLED, never RUNNING.
"""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from mlflow import MlflowClient
from mlflow.entities import Metric, Param
from mlflow.tracking.context.registry import resolve_tags  # user and source, as start_run

from pipeline import io
from pipeline.config import job_name
from pipeline.errors import signals_deferred
from pipeline.pause import pause_point
from pipeline.project import project_commit
from pipeline.steps import layout
from pipeline.tracking.description import job_description, trial_description
from pipeline.tracking.names import trial_title
from pipeline.tracking.params import flatten, nonempty, trial_metrics
from pipeline.tracking.store import CODE_TAG, DIGEST_TAG, ensure_store

CHOICE_TAGS = ("model", "demo", "adjust", "robot", "seed")
NOTE = "mlflow.note.content"  # the run's description in the MLflow UI (Markdown)
# The files of a trial its run holds, as functions of the trial.
TRIAL_FILES = (layout.trial_figure, layout.record, layout.plan, layout.evaluation, layout.model,
               layout.trial_recording)



def _store_call(call: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """One tracking-store call with SIGINT/SIGTERM held back until it returns.

    A signal raised inside a database transaction leaves SQLAlchemy's session unusable, and
    then even marking the run KILLED fails ("Transaction ... is not on the active transaction
    list"); held back, it interrupts between calls instead.
    """
    with signals_deferred():
        return call(*args, **kwargs)


def _log_batch(client, run_id: str, params: dict[str, str] | None = None,
               metrics: list[tuple[str, float, int]] | None = None) -> None:
    """Log params and (key, value, step) metrics in one log_batch call (MLflow splits it where
    its limits ask), with SIGINT/SIGTERM held back (see `_store_call`)."""
    stamp = int(time.time() * 1000)
    _store_call(client.log_batch, run_id,
                params=[Param(k, v) for k, v in (params or {}).items()],
                metrics=[Metric(k, v, stamp, step) for k, v, step in (metrics or [])])


def _log_files(client, run_id: str, paths: list[Path], artifact_path: str | None = None) -> None:
    """Log the files that exist as artifacts of a run."""
    for path in paths:
        if path is not None and Path(path).is_file():
            _store_call(client.log_artifact, run_id, str(path), artifact_path)


@contextlib.contextmanager
def _run(client, experiment_id: str, name: str, tags: dict[str, str],
         times: tuple[float | None, float | None] = (None, None)) -> Iterator[str]:
    """A run as a block, yielding its id: FINISHED at the end, FAILED on an error, KILLED on
    SIGINT/SIGTERM, never left RUNNING.

    `times` are the wall-clock (Unix) start and end of what the run stands for, where known;
    None is the run's own creation or ending. Signals are held while the run is created and while
    it is ended, so a run never escapes both and no signal lands inside those store calls (see
    `_store_call`).
    """
    start_ms, end_ms = (None if t is None else int(1000 * t) for t in times)
    run = _store_call(client.create_run, experiment_id, start_time=start_ms,
                      tags=resolve_tags(tags), run_name=name)
    run_id = run.info.run_id
    try:
        yield run_id
    except KeyboardInterrupt:  # pipeline.errors.Interrupted included
        _store_call(client.set_terminated, run_id, "KILLED")
        raise
    except BaseException:
        _store_call(client.set_terminated, run_id, "FAILED")
        raise
    _store_call(client.set_terminated, run_id, "FINISHED", end_time=end_ms)


def _trial_times(job: Path) -> tuple[float | None, dict[int, tuple[float, float]]]:
    """When the job started and each trial ran (wall clock), from the job's timings.json;
    nothing for a job whose steps ran as DVC stages, which keep no wall times."""
    path = job / layout.TIMINGS
    if not path.is_file():
        return None, {}
    timings = io.read_json(path)
    trials = {int(k): (begin, end) for k, (begin, end) in timings.get("trials_wall", {}).items()}
    return timings.get("started"), trials


def _job_tags(summary: dict, job_dir: Path) -> dict[str, str]:
    """The parent run's tags: the user's choices, the digests, the verdict and the job folder."""
    config = summary["config"]
    return nonempty({
        "model": config["model"]["kind"], "demo": config["demo"]["name"],
        "adjust": config["adjust"]["strategy"], "robot": config["robot"]["name"],
        "seed": config["seed"], DIGEST_TAG: summary["config_digest"],
        CODE_TAG: summary.get("code_digest"),
        "success": str(bool(summary["success"])).lower(),
        "job_dir": Path(job_dir).resolve(),
        # The DVC report leaves the commit out of its outputs; the run keeps it.
        "commit": project_commit(),
    })


def _job_metrics(summary: dict) -> list[tuple[str, float, int]]:
    """The parent run's metrics: the verdict, and learning curves (step = trial) as in Table 1."""
    trials = summary["trials"]
    metrics = [("success", float(bool(summary["success"])), 0), ("trials_run", len(trials), 0)]
    if summary.get("trials_to_success") is not None:
        metrics.append(("trials_to_success", float(summary["trials_to_success"]), 0))
    for trial in trials:
        metrics += [m for m in trial_metrics(trial) if not isinstance(trial[m[0]], bool)]
    return metrics


def _trial_tags(trial: dict, tags: dict[str, str]) -> dict[str, str]:
    """A trial run's tags: the job's choices too, so the UI groups nested runs by them."""
    return nonempty({**{key: tags[key] for key in CHOICE_TAGS},
                     "outcome": trial["outcome"], "kind": trial["kind"],
                     "trial": trial["trial"], "stall_reasons": trial.get("stall_reasons"),
                     "searched": trial.get("searched"), "chosen": trial.get("chosen"),
                     "band_parameter": trial.get("band_parameter")})


def log_job(summary: dict, job: Path, uri: str, experiment: str, rrd: Path | None,
            job_dir: Path | None = None) -> str:
    """Log a job as one MLflow parent run with a nested run per trial; return the parent id.

    `job` holds the files to log; `job_dir` (default `job`) is where they end up, as a tag.
    """
    job = Path(job)
    # Otherwise MLflow prints each run's URL to stdout.
    os.environ.setdefault("MLFLOW_SUPPRESS_PRINTING_URL_TO_STDOUT", "true")
    client = MlflowClient(tracking_uri=uri)
    found = client.get_experiment_by_name(experiment)
    experiment_id = (found.experiment_id if found is not None and found.lifecycle_stage == "active"
                     else ensure_store(uri, experiment, None))
    config = summary["config"]
    params = dict(flatten(config))
    tags = _job_tags(summary, job_dir or job)
    metrics = _job_metrics(summary)

    started, trial_times = _trial_times(job)
    where = Path(job_dir or job).resolve()
    recorded = rrd is not None
    parent_tags = {**tags, NOTE: job_description(summary, where, recorded, bool(trial_times))}
    # The job's run ends when its logging ends (None: set_terminated's own time).
    with _run(client, experiment_id, job_name(config), parent_tags, (started, None)) as parent_id:
        _log_batch(client, parent_id, params, metrics)
        for trial in summary["trials"]:
            k = trial["trial"]
            child_tags = {**_trial_tags(trial, tags), "mlflow.parentRunId": parent_id,
                          NOTE: trial_description(trial, where, recorded, k in trial_times)}
            with _run(client, experiment_id, trial_title(trial), child_tags,
                      trial_times.get(k, (None, None))) as child_id:
                child_params = {**params, "trial": str(k), "kind": str(trial["kind"])}
                _log_batch(client, child_id, child_params, trial_metrics(trial))
                _log_files(client, child_id, [job / path(k) for path in TRIAL_FILES])
            # A test may hold the job here, the parent RUNNING and a trial run logged
            # (pipeline.pause), to check a signal now ends the parent KILLED; else a no-op.
            pause_point("logging")
        _log_files(client, parent_id, [job / layout.SUMMARY, rrd])
        _log_files(client, parent_id, [job / layout.LEARNING_FIGURE], layout.FIGURES)
    return parent_id
