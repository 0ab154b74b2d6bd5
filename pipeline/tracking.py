"""Experiment tracking of a finished job: MLflow runs and Rerun recordings.

MLflow: one parent run per job (tags for the user's choices, the flattened config as params,
the job's verdict and per-trial learning curves as metrics, summary and learning figure as
artifacts) and one nested run per trial (its summary numbers as metrics, its files as
artifacts). The store is SQLite under the project's `outputs/` unless the config names a server;
`ensure_store` creates it once before parallel workers start (racing schema migrations fail)
and, for a server, first checks its `/health` with a short timeout, so an unreachable server
fails in seconds instead of after MLflow's retries (MLFLOW_HTTP_REQUEST_MAX_RETRIES, 7 with
exponential backoff). Parent runs carry the config digest; `finished_run` finds an earlier
FINISHED one so a re-run sweep skips it. A run interrupted by an exception ends FAILED, by
SIGINT/SIGTERM (`pipeline.errors.Interrupted`) KILLED, never RUNNING.

Rerun: `write_recordings` animates hand and pendulum in 3D and plots demonstrated, planned and
actual theta and x on the `sim_time` timeline, one `.rrd` per job plus one per trial.

`mlflow` and `rerun` are imported inside the functions (importing mlflow alone costs ~1 s).
"""

from __future__ import annotations

import contextlib
import json
import os
import time
import urllib.error
import urllib.request
import uuid
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pipeline import io
from pipeline.config import job_name, project_commit
from pipeline.errors import signals_deferred
from pipeline.pause import pause_point
from stages.vocabulary import FRAME_DT, THETA, InputError, X

if TYPE_CHECKING:
    from mlflow.entities import Run

MAX_PARAM_VALUE = 500  # MLflow's historical param value limit (3.x allows 6000); stay portable
PARAMS_PER_BATCH = 100
METRICS_PER_BATCH = 1000
TIMELINE = "sim_time"
HEALTH_TIMEOUT_S = 5.0  # a live server answers /health in milliseconds
DIGEST_TAG = "config_digest"
CODE_TAG = "code_digest"


# ---------------------------------------------------------------------------------------------
# MLflow


def default_store(project_root: Path) -> tuple[str, str]:
    """The SQLite tracking URI and artifact root under outputs/ of DVC_ROOT or project_root."""
    root = Path(os.environ.get("DVC_ROOT") or project_root).resolve()
    outputs = root / "outputs"
    return f"sqlite:///{outputs / 'mlflow.db'}", str(outputs / "mlartifacts")


def _sqlite_path(uri: str) -> Path | None:
    """The database file of a sqlite:/// URI, or None for other stores."""
    prefix = "sqlite:///"
    if not uri.startswith(prefix):
        return None
    return Path(uri[len(prefix):].split("?", 1)[0])


def _artifact_location(uri: str, experiment: str, artifact_root: str | None) -> str | None:
    """Where the experiment's artifacts go: artifact_root/<experiment>, beside a SQLite db."""
    if artifact_root is None:
        db = _sqlite_path(uri)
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
    from mlflow import MlflowClient
    from mlflow.exceptions import MlflowException

    check_server(uri)
    db = _sqlite_path(uri)
    if db is not None:
        db.resolve().parent.mkdir(parents=True, exist_ok=True)
    client = MlflowClient(tracking_uri=uri)
    found = client.get_experiment_by_name(experiment)
    if found is not None:
        if found.lifecycle_stage == "deleted":
            client.restore_experiment(found.experiment_id)
        return found.experiment_id
    try:
        return client.create_experiment(
            experiment, artifact_location=_artifact_location(uri, experiment, artifact_root))
    except MlflowException:  # another process created it between the lookup and now
        found = client.get_experiment_by_name(experiment)
        if found is None:
            raise
        return found.experiment_id


def finished_run(uri: str, experiment: str, digest: str, code: str) -> Run | None:
    """The newest FINISHED parent run of `experiment` with config `digest` and `code`, or None."""
    from mlflow import MlflowClient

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


def _param_value(value: Any) -> str:
    """A config value as an MLflow param string (JSON for non-strings), within the limit."""
    text = value if isinstance(value, str) else json.dumps(value)
    return text[:MAX_PARAM_VALUE]


def flatten(config: dict, prefix: str = "") -> Iterator[tuple[str, str]]:
    """The nested config as (dot.key, string value) pairs."""
    for key, value in config.items():
        if isinstance(value, dict):
            yield from flatten(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", _param_value(value)


def _numeric(value: Any) -> float | None:
    """A metric value: numbers as float, booleans as 0/1, anything else None."""
    if isinstance(value, bool):
        return float(value)
    if isinstance(value, int | float):
        return float(value)
    return None


def _log_batch(client, run_id: str, params: dict[str, str] | None = None,
               metrics: list[tuple[str, float, int]] | None = None) -> None:
    """Log params and (key, value, step) metrics in as few log_batch calls as the limits allow.

    Each store call holds SIGINT/SIGTERM back (see `_store_call`).
    """
    from mlflow.entities import Metric, Param

    stamp = int(time.time() * 1000)
    items = [Param(k, v) for k, v in (params or {}).items()]
    for i in range(0, len(items), PARAMS_PER_BATCH):
        _store_call(client.log_batch, run_id, params=items[i:i + PARAMS_PER_BATCH])
    points = [Metric(k, v, stamp, step) for k, v, step in (metrics or [])]
    for i in range(0, len(points), METRICS_PER_BATCH):
        _store_call(client.log_batch, run_id, metrics=points[i:i + METRICS_PER_BATCH])


def _store_call(call: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """One tracking-store call with SIGINT/SIGTERM held back until it returns.

    A signal raised inside a database transaction leaves SQLAlchemy's session unusable, and
    then even marking the run KILLED fails (seen: "Transaction ... is not on the active
    transaction list"); held back, it interrupts between calls instead.
    """
    with signals_deferred():
        return call(*args, **kwargs)


def _log_files(client, run_id: str, paths: list[Path], artifact_path: str | None = None) -> None:
    """Log the files that exist as artifacts of a run."""
    for path in paths:
        if path is not None and Path(path).is_file():
            _store_call(client.log_artifact, run_id, str(path), artifact_path)


def _trial_metrics(trial: dict) -> list[tuple[str, float, int]]:
    """Every numeric field of a trial summary as (key, value, step 0); None fields are left out."""
    values = ((k, _numeric(v)) for k, v in trial.items() if k != "trial")
    return [(k, v, 0) for k, v in values if v is not None]


@contextlib.contextmanager
def _run(**start: Any) -> Iterator[Any]:
    """mlflow.start_run(**start) as a block whose run ends KILLED on SIGINT/SIGTERM, never RUNNING.

    Signals are held while the run is created and while it is ended (FINISHED, FAILED on an
    error, KILLED on a signal), so a run never escapes both and no signal lands inside those
    store calls (see `_store_call`).
    """
    import mlflow

    active = _store_call(mlflow.start_run, **start)
    try:
        yield active
    except KeyboardInterrupt:  # pipeline.errors.Interrupted included
        _store_call(mlflow.end_run, "KILLED")
        raise
    except BaseException:
        _store_call(mlflow.end_run, "FAILED")
        raise
    _store_call(mlflow.end_run, "FINISHED")


CHOICE_TAGS = ("model", "demo", "adjust", "robot", "seed")


def log_job(summary: dict, job: Path, uri: str, experiment: str, rrd: Path | None,
            job_dir: Path | None = None) -> str:
    """Log a job as one MLflow parent run with a nested run per trial; return the parent id.

    `job` holds the files to log; `job_dir` (default `job`) is where they end up, as a tag.
    """
    import mlflow
    from mlflow import MlflowClient

    job = Path(job)
    os.environ.setdefault("MLFLOW_SUPPRESS_PRINTING_URL_TO_STDOUT", "true")  # 2 lines per run
    mlflow.set_tracking_uri(uri)
    client = MlflowClient(tracking_uri=uri)
    found = client.get_experiment_by_name(experiment)
    experiment_id = (found.experiment_id if found is not None and found.lifecycle_stage == "active"
                     else ensure_store(uri, experiment, None))
    config = summary["config"]
    params = dict(flatten(config))
    trials = summary["trials"]
    tags = {
        "model": config["model"]["kind"], "demo": config["demo"]["name"],
        "adjust": config["adjust"]["strategy"], "robot": config["robot"]["name"],
        "seed": str(config["seed"]), DIGEST_TAG: summary["config_digest"],
        CODE_TAG: summary.get("code_digest", ""),
        "success": str(bool(summary["success"])).lower(),
        "job_dir": str(Path(job_dir or job).resolve()),
    }
    commit = project_commit()
    if commit:  # the DVC report leaves the commit out of its outputs; the run keeps it
        tags["commit"] = commit
    metrics = [("success", float(bool(summary["success"])), 0), ("trials_run", len(trials), 0)]
    if summary.get("trials_to_success") is not None:
        metrics.append(("trials_to_success", float(summary["trials_to_success"]), 0))
    # Learning curves on the parent (step = trial), like the paper's Table 1.
    for trial in trials:
        metrics += [(k, v, trial["trial"]) for k, v, _ in _trial_metrics(trial)
                    if not isinstance(trial[k], bool)]

    with _run(experiment_id=experiment_id, run_name=job_name(config),
              tags=tags) as parent:
        parent_id = parent.info.run_id
        _log_batch(client, parent_id, params, metrics)
        for trial in trials:
            k = trial["trial"]
            folder = job / "trials" / str(k)
            # The job's choices on every trial too, so the UI groups nested runs by them.
            child_tags = {**{key: tags[key] for key in CHOICE_TAGS},
                          "outcome": str(trial["outcome"]), "kind": str(trial["kind"]),
                          "trial": str(k), "stall_reasons": trial.get("stall_reasons") or "",
                          "searched": trial.get("searched") or "",
                          "chosen": trial.get("chosen") or ""}
            with _run(experiment_id=experiment_id, run_name=f"trial {k}",
                      nested=True, tags=child_tags) as child:
                child_id = child.info.run_id
                child_params = {**params, "trial": str(k), "kind": str(trial["kind"])}
                _log_batch(client, child_id, child_params, _trial_metrics(trial))
                _log_files(client, child_id, [folder / name for name in (
                    "trial.png", "record.npz", "plan.npz", "evaluation.json", "model.json",
                    "trial.rrd")])
            # A test may hold the job here, the parent RUNNING and a trial run logged
            # (pipeline.pause), to check a signal now ends the parent KILLED; else a no-op.
            pause_point("logging")
        _log_files(client, parent_id, [job / "summary.json", rrd])
        _log_files(client, parent_id, [job / "figures" / "learning.png"], "figures")
    return parent_id


# ---------------------------------------------------------------------------------------------
# Rerun


@dataclass(frozen=True)
class _Geometry:
    """What the 3D animation needs of the robot."""

    rod_length_m: float = 0.31
    tip_radius_m: float = 0.02
    workspace_m: float = 0.5


SERIES_COLORS = {"demo": (0, 0, 0), "target": (44, 160, 44), "planned": (255, 127, 14),
                 "estimated": (148, 103, 189), "actual": (31, 119, 180)}


def _geometry(config: dict) -> _Geometry:
    """Pendulum and workspace dimensions from the summary's config (defaults if absent)."""
    robot = config.get("robot", {})
    pendulum, hand = robot.get("pendulum", {}), robot.get("hand", {})
    default = _Geometry()
    return _Geometry(
        rod_length_m=float(pendulum.get("rod_length_m", default.rod_length_m)),
        tip_radius_m=float(pendulum.get("tip_radius_m", default.tip_radius_m)),
        # null for a model's own workspace (robot.path): drawn at the default's
        workspace_m=float(hand.get("workspace_m") or default.workspace_m),
    )


def _series(rec, path: str, t: np.ndarray, values: np.ndarray, name: str) -> None:
    """Send one scalar time series in bulk, with its static line style."""
    import rerun as rr

    rec.log(path, rr.SeriesLines(colors=[SERIES_COLORS[name]], names=[name],
                                 widths=[2.0 if name == "actual" else 1.2]), static=True)
    rec.send_columns(path, indexes=[rr.TimeColumn(TIMELINE, duration=np.asarray(t, float))],
                     columns=rr.Scalars.columns(scalars=np.asarray(values, float)))


def _log_trial(rec, trial: int, job: Path, demo, geometry: _Geometry) -> None:
    """Log trial `trial` under trial_K/: the robot in 3D and theta, x series on sim_time."""
    import rerun as rr

    folder = Path(job) / "trials" / str(trial)
    record = io.load_record(folder / "record.npz")
    plan = io.load_plan(folder / "plan.npz")
    root = f"trial_{trial}"
    t = np.asarray(record.t, float)
    time_column = [rr.TimeColumn(TIMELINE, duration=t)]
    theta, x = record.true_states[:, THETA], record.true_states[:, X]
    zeros = np.zeros_like(x)
    length = geometry.rod_length_m
    hand = np.column_stack([x, zeros, zeros])
    tip = np.column_stack([x - length * np.sin(theta), zeros, length * np.cos(theta)])

    rec.log(f"{root}/robot", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    w = geometry.workspace_m
    rec.log(f"{root}/robot/rail", rr.LineStrips3D([[[-w, 0, 0], [w, 0, 0]]], radii=0.004,
                                                  colors=[(128, 128, 128)]), static=True)
    rec.log(f"{root}/robot/hand", rr.Boxes3D(half_sizes=[0.04, 0.03, 0.02],
                                             colors=[(90, 90, 90)]), static=True)
    rec.send_columns(f"{root}/robot/hand", indexes=time_column,
                     columns=rr.Transform3D.columns(translation=hand))
    rec.log(f"{root}/robot/pendulum", rr.LineStrips3D.from_fields(
        radii=[0.006], colors=[(31, 119, 180)]), static=True)
    rec.send_columns(f"{root}/robot/pendulum", indexes=time_column,
                     columns=rr.LineStrips3D.columns(strips=np.stack([hand, tip], axis=1)))
    rec.log(f"{root}/robot/tip", rr.Points3D.from_fields(
        radii=[geometry.tip_radius_m], colors=[(214, 39, 40)]), static=True)
    rec.send_columns(f"{root}/robot/tip", indexes=time_column,
                     columns=rr.Points3D.columns(positions=tip))

    plan_t = np.arange(len(plan.states)) * FRAME_DT
    target_t = np.arange(len(plan.target.states)) * FRAME_DT
    for name, index in (("theta", THETA), ("x", X)):
        _series(rec, f"{root}/{name}/demo", demo.t, demo.states[:, index], "demo")
        _series(rec, f"{root}/{name}/target", target_t, plan.target.states[:, index], "target")
        _series(rec, f"{root}/{name}/planned", plan_t, plan.states[:, index], "planned")
        _series(rec, f"{root}/{name}/estimated", t, record.estimated[:, index], "estimated")
        _series(rec, f"{root}/{name}/actual", t, record.true_states[:, index], "actual")


def _trial_view(trial: int):
    """The blueprint of one trial: 3D robot beside theta and x plots."""
    import rerun.blueprint as rrb

    root = f"trial_{trial}"
    return rrb.Horizontal(
        rrb.Spatial3DView(origin=f"{root}/robot", name=f"trial {trial}: robot"),
        rrb.Vertical(rrb.TimeSeriesView(origin=f"{root}/theta", name="theta (rad)"),
                     rrb.TimeSeriesView(origin=f"{root}/x", name="hand x (m)")),
        name=f"trial {trial}",
    )


def _save_recording(path: Path, application: str, recording_id: str, name: str, blueprint,
                    log) -> None:
    """Write one .rrd atomically: stream into a temporary file, then rename over `path`."""
    import rerun as rr

    with io.atomic_output(Path(path)) as tmp:
        rec = rr.RecordingStream(application, recording_id=recording_id)
        rec.save(str(tmp), default_blueprint=blueprint)
        rec.send_recording_name(name)
        log(rec)
        rec.flush()
        rec.disconnect()


def _ran(job: Path, trials: list[int]) -> list[int]:
    """The trials of the list that ran (evaluation.json present and not a skip marker)."""
    ran = []
    for k in sorted(set(trials)):
        path = Path(job) / "trials" / str(k) / "evaluation.json"
        if path.exists() and not io.read_json(path).get("skipped", False):
            ran.append(k)
    return ran


def write_recordings(job: Path, trials: list[int], application: str = "swingup") -> Path:
    """Write job/swingup.rrd with every trial and trials/K/trial.rrd; return the job's file."""
    import rerun.blueprint as rrb

    job = Path(job)
    summary_path = job / "summary.json"
    summary = io.read_json(summary_path) if summary_path.exists() else {}
    config = summary.get("config", {})
    digest = summary.get("config_digest") or uuid.uuid4().hex[:16]
    name = job_name(config) if config else job.name
    geometry = _geometry(config)
    demo = io.load_demonstration(job / "ingest" / "demonstration.npz")
    ran = _ran(job, trials)

    for k in ran:
        _save_recording(job / "trials" / str(k) / "trial.rrd", application, f"{digest}-trial{k}",
                        f"{name} trial {k}", rrb.Blueprint(_trial_view(k)),
                        lambda rec, k=k: _log_trial(rec, k, job, demo, geometry))

    def log_all(rec) -> None:
        """Every trial into the job's recording."""
        for k in ran:
            _log_trial(rec, k, job, demo, geometry)

    path = job / "swingup.rrd"
    views = [_trial_view(k) for k in ran]
    blueprint = rrb.Blueprint(rrb.Tabs(*views)) if views else None
    _save_recording(path, application, digest, name, blueprint, log_all)
    return path


__all__ = ["check_server", "default_store", "ensure_store", "finished_run", "log_job",
           "run_location", "write_recordings"]
