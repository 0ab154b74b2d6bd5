"""MLflow stores and runs as the tracking tests check them: a real `mlflow server`, the UI
command (`python -m pipeline.ui`), and what a job's parent and trial runs must hold (shared by
test_tracking_reliability, test_launchers, test_ui and test_remote_viewing)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest
from runs import free_port

from pipeline.project import PROJECT_ROOT

MLFLOW = Path(sys.executable).with_name("mlflow")
SERVER_START_S = 120
UI_START_S = 180  # the UI's server answers in about 12 s on an idle 2-core machine
ENV = {**os.environ, "MPLBACKEND": "Agg", "DVC_NO_ANALYTICS": "1"}


def sqlite_uri(folder: Path) -> str:
    """A SQLite tracking URI in `folder` (the store does not exist yet)."""
    return f"sqlite:///{folder / 'mlflow.db'}"


def mlflow_client(uri: str) -> Any:
    """An MlflowClient on `uri`."""
    from mlflow import MlflowClient

    return MlflowClient(tracking_uri=uri)


def store_runs(uri: str, experiment: str, query: str = "") -> list[Any]:
    """Every run of the experiment matching the filter, whatever its status."""
    from mlflow.entities import ViewType

    client = mlflow_client(uri)
    found = client.get_experiment_by_name(experiment)
    if found is None:
        return []
    return client.search_runs([found.experiment_id], query, run_view_type=ViewType.ALL,
                              max_results=10_000)


def parent_runs(uri: str, experiment: str) -> list[Any]:
    """The parent (job) runs of the experiment."""
    return [r for r in store_runs(uri, experiment) if "mlflow.parentRunId" not in r.data.tags]


def child_runs(uri: str, experiment: str, parent_id: str) -> list[Any]:
    """The nested (trial) runs of one parent run."""
    return store_runs(uri, experiment, f"tags.mlflow.parentRunId = '{parent_id}'")


def is_metric(value: Any) -> bool:
    """Whether a summary value is logged as a metric (numbers and booleans, not None)."""
    return isinstance(value, bool | int | float)


def expected_points(summary: dict) -> tuple[int, list[int]]:
    """Metric points the parent run and each trial run should hold, from summary.json alone."""
    trials = summary["trials"]
    per_trial = [sum(is_metric(v) for k, v in t.items() if k != "trial") for t in trials]
    curves = sum(is_metric(v) and not isinstance(v, bool)
                 for t in trials for k, v in t.items() if k != "trial")
    verdict = 2 + (summary["trials_to_success"] is not None)  # success, trials_run, (to_success)
    return verdict + curves, per_trial


def metric_points(uri: str, run: Any) -> int:
    """Metric points stored for a run (every step of every key)."""
    client = mlflow_client(uri)
    return sum(len(client.get_metric_history(run.info.run_id, key)) for key in run.data.metrics)


def artifact_files(uri: str, run_id: str, path: str | None = None) -> set[str]:
    """Every artifact file of a run, as paths relative to its artifact root."""
    client = mlflow_client(uri)
    found = set()
    for item in client.list_artifacts(run_id, path):
        found |= artifact_files(uri, run_id, item.path) if item.is_dir else {item.path}
    return found


def check_job_runs(uri: str, experiment: str, summary: dict) -> tuple[int, int, int]:
    """Assert the job's one FINISHED parent and its trials hold everything the summary says.

    Returns the counts checked: parent runs, nested runs, metric points.
    """
    parents = [r for r in parent_runs(uri, experiment)
               if r.data.tags.get("config_digest") == summary["config_digest"]]
    assert len(parents) == 1, [p.info.status for p in parents]
    parent = parents[0]
    assert parent.info.status == "FINISHED"
    parent_points, trial_points = expected_points(summary)
    assert metric_points(uri, parent) == parent_points
    assert {"summary.json", "figures/learning.png"} <= artifact_files(uri, parent.info.run_id)
    children = sorted(child_runs(uri, experiment, parent.info.run_id),
                      key=lambda r: int(r.data.tags["trial"]))
    assert [int(c.data.tags["trial"]) for c in children] == [t["trial"] for t in summary["trials"]]
    for child, trial, points in zip(children, summary["trials"], trial_points, strict=True):
        assert child.info.status == "FINISHED"
        assert child.data.metrics["max_height"] == pytest.approx(trial["max_height"])
        assert metric_points(uri, child) == points
        files = artifact_files(uri, child.info.run_id)
        assert {"trial.png", "record.npz", "evaluation.json"} <= files
    return 1, len(children), parent_points + sum(trial_points)


@contextmanager
def running_server(folder: Path) -> Iterator[tuple[str, Path]]:
    """A real `mlflow server` on 127.0.0.1 over a SQLite store and artifact folder in `folder`;
    its URI and artifact folder while the block runs, its process group ended after it."""
    port = free_port()
    uri = f"http://127.0.0.1:{port}"
    artifacts = folder / "artifacts"
    with open(folder / "server.log", "w") as log:
        server = subprocess.Popen(
            [str(MLFLOW), "server", "--host", "127.0.0.1", "--port", str(port), "--workers", "1",
             "--backend-store-uri", sqlite_uri(folder), "--artifacts-destination", str(artifacts)],
            cwd=folder, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
            env={**ENV, "MLFLOW_SERVER_ENABLE_JOB_EXECUTION": "false"},
        )
        try:
            wait_healthy(uri, server, folder / "server.log")
            yield uri, artifacts
        finally:
            os.killpg(server.pid, signal.SIGTERM)
            try:
                server.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(server.pid, signal.SIGKILL)
                server.wait()


def wait_healthy(uri: str, server: subprocess.Popen, log: Path) -> None:
    """Wait until the server answers /health with OK; fail if it exits or takes too long."""
    deadline = time.monotonic() + SERVER_START_S
    while True:
        assert server.poll() is None, log.read_text()[-2000:]
        try:
            with urllib.request.urlopen(f"{uri}/health", timeout=1) as response:
                if response.read() == b"OK":
                    return
        except OSError:
            pass
        assert time.monotonic() < deadline, "mlflow server did not start"
        time.sleep(0.5)


def started_ui(args: list[str]) -> tuple[subprocess.Popen, list[str]]:
    """Start `python -m pipeline.ui ARGS`; return it and the lines it printed up to the URL
    (`MLflow UI: ...`, the last), once its server answers."""
    ui = subprocess.Popen([sys.executable, "-m", "pipeline.ui", *args], cwd=PROJECT_ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                          start_new_session=True)
    printed: list[str] = []
    ready = threading.Event()

    def read() -> None:
        """Collect the command's lines until it prints the URL (or exits)."""
        for line in ui.stdout:
            printed.append(line)
            if line.startswith("MLflow UI: "):
                break
        ready.set()

    threading.Thread(target=read, daemon=True).start()
    if not ready.wait(UI_START_S) or not printed or not printed[-1].startswith("MLflow UI: "):
        os.killpg(ui.pid, signal.SIGKILL)
        ui.wait()
        pytest.fail(f"no URL printed in {UI_START_S} s: {printed}")
    return ui, printed
