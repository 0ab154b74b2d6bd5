"""The MLflow runs of a job as a person sees them, and `python -m pipeline.ui` (`make ui`) on a
copied `outputs/` folder: a real job, a real SQLite store, a real `mlflow server` over HTTP."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import urllib.request
from pathlib import Path

import pytest
from mlflow_runs import started_ui
from runs import free_port

from pipeline.config import compose
from pipeline.job import run_job
from pipeline.project import PROJECT_ROOT
from pipeline.ui import moved, relocate, runs_url

EXPERIMENT = "ui"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    """A project's outputs/ after one default job logged to its SQLite store."""
    outputs = tmp_path_factory.mktemp("project") / "outputs"
    config = compose(["seed=0", f"tracking.uri=sqlite:///{outputs}/mlflow.db",
                      f"tracking.experiment={EXPERIMENT}"])
    run_job(config, outputs / "job")
    return outputs


def _runs(uri: str) -> tuple[object, list, list]:
    """The experiment, its parent runs and its nested runs."""
    from mlflow import MlflowClient

    client = MlflowClient(tracking_uri=uri)
    experiment = client.get_experiment_by_name(EXPERIMENT)
    runs = client.search_runs([experiment.experiment_id])
    parents = [r for r in runs if "mlflow.parentRunId" not in r.data.tags]
    return experiment, parents, [r for r in runs if r not in parents]


@pytest.mark.slow
def test_runs_are_named_stepped_timed_described_and_open_in_the_runs_view(finished):
    """Trial runs named by number, kind and outcome; metrics at step = trial; real times;
    no empty tags; descriptions that say how to open the recording; the ML runs view."""
    from mlflow import MlflowClient

    uri = f"sqlite:///{finished}/mlflow.db"
    summary = json.loads((finished / "job" / "summary.json").read_text())
    experiment, parents, children = _runs(uri)
    assert experiment.tags["mlflow.experimentKind"] == "custom_model_development"
    (parent,) = parents
    names = sorted(r.info.run_name for r in children)
    assert names == sorted(f"trial {t['trial']} · {t['kind']} · {t['outcome']}"
                           for t in summary["trials"])
    assert "trial 2 · planned · success" in names
    client = MlflowClient(tracking_uri=uri)
    timings = json.loads((finished / "job" / "timings.json").read_text())
    for run in children:
        k = int(run.data.tags["trial"])
        steps = {m.step for m in client.get_metric_history(run.info.run_id, "max_height")}
        assert steps == {k}
        begin, end = timings["trials_wall"][str(k)]
        assert (run.info.start_time, run.info.end_time) == (int(1000 * begin), int(1000 * end))
        note = run.data.tags["mlflow.note.content"]
        assert f"rerun {finished / 'job' / 'trials' / str(k) / 'trial.rrd'}" in note
    for run in [parent, *children]:
        assert all(value != "" for value in run.data.tags.values()), run.data.tags
    assert "stall_reasons" not in children[0].data.tags  # the default job never stalls
    note = parent.data.tags["mlflow.note.content"]
    assert f"Swung up and balanced on trial {summary['trials_to_success']}" in note
    assert f"rerun {finished / 'job' / 'swingup.rrd'}" in note
    assert parent.info.start_time == int(1000 * timings["started"])


def test_relocation_reroots_only_paths_inside_an_artifact_folder(tmp_path):
    """Locations inside mlartifacts/ follow the store; other stores' locations are kept."""
    artifacts = tmp_path / "mlartifacts"
    assert moved("file:///old/place/outputs/mlartifacts/swingup/abc/artifacts", artifacts) == \
        (artifacts / "swingup" / "abc" / "artifacts").as_uri()
    assert moved("/old/outputs/mlartifacts/e", artifacts) == (artifacts / "e").as_uri()
    for kept in ("s3://bucket/mlartifacts/e", "mlflow-artifacts:/1", "/work/main/mlruns/0"):
        assert moved(kept, artifacts) is None


def _serve(outputs: Path, port: int) -> tuple[subprocess.Popen, str]:
    """Start the UI command on `outputs`; return it and the URL it prints once it answers."""
    ui, printed = started_ui(["--outputs", str(outputs), "--experiment", EXPERIMENT,
                              "--port", str(port)])
    return ui, printed[-1].split()[2]


@pytest.mark.slow
def test_ui_serves_a_copied_outputs_folder_with_its_artifacts(finished, tmp_path):
    """Copy outputs/ elsewhere and put the original out of reach, then start the UI command on
    the copy: a nested run's PNG and .rrd come over HTTP, the same bytes as the copy's."""
    from mlflow import MlflowClient

    copy = tmp_path / "elsewhere" / "outputs"
    shutil.copytree(finished, copy)
    aside = finished.with_name("out-of-reach")
    finished.rename(aside)  # the store's recorded paths now lead nowhere
    try:
        port = free_port()
        ui, url = _serve(copy, port)
        try:
            base = f"http://127.0.0.1:{port}"
            experiment = MlflowClient(tracking_uri=base).get_experiment_by_name(EXPERIMENT)
            assert url == runs_url(base, experiment.experiment_id)
            _, _, children = _runs(base)
            trial = next(r for r in children if r.data.tags["trial"] == "1")
            for name, magic in (("trial.png", PNG), ("trial.rrd", b"")):
                query = f"{base}/get-artifact?path={name}&run_uuid={trial.info.run_id}"
                with urllib.request.urlopen(query, timeout=30) as response:
                    body = response.read()
                assert body == (copy / "job" / "trials" / "1" / name).read_bytes()
                assert body.startswith(magic) and len(body) > 10_000
        finally:
            ui.terminate()
            ui.wait(timeout=60)
        assert ui.returncode == 0
        with pytest.raises(OSError):  # the server went with the command
            urllib.request.urlopen(f"http://127.0.0.1:{port}/health", timeout=5)
        assert relocate(copy / "mlflow.db") == 0  # already pointing at the copy
    finally:
        aside.rename(finished)


def test_ui_without_a_store_is_one_line_exit_2(tmp_path):
    """No mlflow.db in the folder: one line naming it, exit status 2, nothing created."""
    result = subprocess.run([sys.executable, "-m", "pipeline.ui", "--outputs", str(tmp_path),
                             "--experiment", EXPERIMENT], cwd=PROJECT_ROOT, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 2
    assert result.stderr.strip().count("\n") == 0 and "mlflow.db" in result.stderr
    assert list(tmp_path.iterdir()) == []
