"""The MLflow store: its URI, creating it (or checking a server) once, finished-run lookup.

The store is SQLite under the project's `outputs/` unless the config names a server.
`ensure_store` creates it once before parallel workers start (racing schema migrations fail)
and, for a server, first checks its `/health` with a short timeout, so an unreachable server
fails in seconds instead of after MLflow's retries (MLFLOW_HTTP_REQUEST_MAX_RETRIES, 7 with
exponential backoff). Parent runs carry the config digest and the code digest; `finished_run`
finds an earlier FINISHED one so a re-run sweep skips it.
"""

from __future__ import annotations

import os
import urllib.error
import urllib.request
from pathlib import Path
from typing import TYPE_CHECKING

from stages.errors import InputError

if TYPE_CHECKING:
    from mlflow.entities import Run

HEALTH_TIMEOUT_S = 5.0  # a live server answers /health at once; a dead one must fail fast
DIGEST_TAG = "config_digest"
# MLflow 3's UI opens an experiment of this kind in its runs view ("Model training"), not in
# the GenAI view that a new experiment without the tag opens in.
KIND_TAG, KIND = "mlflow.experimentKind", "custom_model_development"
CODE_TAG = "code_digest"


def default_store(project_root: Path) -> tuple[str, str]:
    """The SQLite tracking URI and artifact root under outputs/ of DVC_ROOT or project_root."""
    root = Path(os.environ.get("DVC_ROOT") or project_root).resolve()
    outputs = root / "outputs"
    return f"sqlite:///{outputs / 'mlflow.db'}", str(outputs / "mlartifacts")


def sqlite_path(uri: str) -> Path | None:
    """The database file of a sqlite:/// URI, or None for other stores."""
    prefix = "sqlite:///"
    if not uri.startswith(prefix):
        return None
    return Path(uri[len(prefix):].split("?", 1)[0])


def _artifact_location(uri: str, experiment: str, artifact_root: str | None) -> str | None:
    """Where the experiment's artifacts go: artifact_root/<experiment>, beside a SQLite db."""
    if artifact_root is None:
        db = sqlite_path(uri)
        if db is None:
            return None  # a tracking server chooses its own artifact store
        artifact_root = str(db.resolve().parent / "mlartifacts")
    if "://" in artifact_root:
        return f"{artifact_root.rstrip('/')}/{experiment}"
    return (Path(artifact_root).resolve() / experiment).as_uri()


def is_server(uri: str) -> bool:
    """Whether the tracking URI names an MLflow server (http or https)."""
    return uri.startswith(("http://", "https://"))


def check_server(uri: str, timeout_s: float = HEALTH_TIMEOUT_S) -> None:
    """Raise a one-line InputError unless the MLflow server at `uri` answers /health with OK."""
    if not is_server(uri):
        return
    url = f"{uri.rstrip('/')}/health"
    expected = "expected a running `mlflow server` (or tracking=sqlite)"
    try:
        with urllib.request.urlopen(url, timeout=timeout_s) as response:
            body = response.read(64).decode(errors="replace").strip()
    except (urllib.error.URLError, OSError, ValueError) as error:
        reason = getattr(error, "reason", None) or error
        raise InputError(f"config tracking.uri = {uri!r}: no answer from {url} ({reason}); "
                         f"{expected}") from None
    if body != "OK":
        raise InputError(f"config tracking.uri = {uri!r}: {url} answered {body[:40]!r}, not "
                         f"'OK'; {expected}")


def ensure_store(uri: str, experiment: str, artifact_root: str | None) -> str:
    """Check a server or create a SQLite store, create the experiment if missing; return its id."""
    # MLflow takes 1.4 s to import: a job loads this module, and only its worker the client.
    from mlflow import MlflowClient
    from mlflow.exceptions import MlflowException

    check_server(uri)
    db = sqlite_path(uri)
    if db is not None:
        db.resolve().parent.mkdir(parents=True, exist_ok=True)
    client = MlflowClient(tracking_uri=uri)
    found = client.get_experiment_by_name(experiment)
    if found is not None:
        if found.lifecycle_stage == "deleted":
            client.restore_experiment(found.experiment_id)
        if found.tags.get(KIND_TAG) != KIND:
            client.set_experiment_tag(found.experiment_id, KIND_TAG, KIND)
        return found.experiment_id
    try:
        return client.create_experiment(
            experiment, artifact_location=_artifact_location(uri, experiment, artifact_root),
            tags={KIND_TAG: KIND})
    except MlflowException:  # another process created it between the lookup and now
        found = client.get_experiment_by_name(experiment)
        if found is None:
            raise
        return found.experiment_id


def finished_run(uri: str, experiment: str, digest: str, code: str) -> Run | None:
    """The newest FINISHED parent run of `experiment` with config `digest` and `code`, or None."""
    from mlflow import MlflowClient  # in the worker only, as in `ensure_store` (1.4 s)

    client = MlflowClient(tracking_uri=uri)
    found = client.get_experiment_by_name(experiment)
    if found is None or found.lifecycle_stage != "active":
        return None
    runs = client.search_runs(
        [found.experiment_id],
        f"tags.{DIGEST_TAG} = '{digest}' and tags.{CODE_TAG} = '{code}' "
        "and attributes.status = 'FINISHED'",
        order_by=["attributes.start_time DESC"], max_results=10)
    return next((r for r in runs if "mlflow.parentRunId" not in r.data.tags), None)


def run_location(run: Run, uri: str) -> str:
    """Where a run is, in one phrase: its page on a server, else its id, store and job folder."""
    info = run.info
    if is_server(uri):
        where = f"{uri.rstrip('/')}/#/experiments/{info.experiment_id}/runs/{info.run_id}"
    else:
        where = f"run {info.run_id} in {uri}"
    folder = run.data.tags.get("job_dir")
    return where + (f", job folder {folder}" if folder else "")
