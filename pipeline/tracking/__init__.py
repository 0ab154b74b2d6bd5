"""Experiment tracking of a finished job: MLflow runs and Rerun recordings.

`store` finds or creates the MLflow store and earlier finished runs, `params` turns a config
and trial summaries into MLflow params and metrics, `runs` logs a job's parent and nested runs,
`recording` writes its Rerun recordings. This module only re-exports them.
"""

from pipeline.tracking.params import flatten
from pipeline.tracking.recording import write_recordings
from pipeline.tracking.runs import log_job
from pipeline.tracking.store import (
    check_server,
    default_store,
    ensure_store,
    finished_run,
    is_server,
    run_location,
    sqlite_path,
)

__all__ = ["check_server", "default_store", "ensure_store", "finished_run", "flatten",
           "is_server", "log_job", "run_location", "sqlite_path", "write_recordings"]
