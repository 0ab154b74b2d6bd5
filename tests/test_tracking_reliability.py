"""Tracking reliability on real components: a real `mlflow server`, real SQLite stores, real
subprocesses of the Hydra app and the DVC report stage, real signals.

- A job logs to a real server and its runs read back; an unreachable server stops the job in
  seconds with one line, exit status 2, before any trial runs.
- SIGINT/SIGTERM sent while the job waits at a pause point (`pipeline.pause`): after trial 1
  they leave no run and no files; while logging, the runs end KILLED. A `kill -9` of a sweep
  leaves its job's staging folder, which the sweep run again into its folder removes.
- A re-run skips jobs whose config already FINISHED (digest tag) and runs the missing ones;
  the DVC report stage logs once.
- 8 joblib workers writing to one fresh SQLite store lose no run, metric point or artifact.
"""

from __future__ import annotations

import http.server
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import pytest
import yaml
from mlflow_runs import (
    ENV,
    check_job_runs,
    child_runs,
    mlflow_client,
    parent_runs,
    sqlite_uri,
    store_runs,
)
from runs import free_port

from pipeline.config import compose
from pipeline.pause import PAUSE_ENV
from pipeline.project import PROJECT_ROOT
from stages.errors import InputError

PAUSED_S = 900  # a job reaches its pause point in well under a minute on an idle machine


def _start(args: list[str], module: str = "pipeline.run", cwd: Path = PROJECT_ROOT,
           env: dict[str, str] = ENV) -> subprocess.Popen:
    """Start `python -m module args` in its own session, capturing its output."""
    return subprocess.Popen([sys.executable, "-m", module, *args], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)


def _finish(proc: subprocess.Popen, timeout: float = 900) -> tuple[int, str, str]:
    """Wait for a process started by `_start`; its status, stdout and stderr."""
    out, err = proc.communicate(timeout=timeout)
    return proc.returncode, out, err


def _app(args: list[str], module: str = "pipeline.run", cwd: Path = PROJECT_ROOT
         ) -> tuple[int, str, str]:
    """Run the Hydra app (or another module) to completion."""
    return _finish(_start(args, module, cwd))


def _lines(text: str) -> list[str]:
    """The non-blank lines of a stream, MLflow's own INFO log lines left out."""
    return [line for line in text.splitlines()
            if line.strip() and " INFO mlflow." not in line]


# ---------------------------------------------------------------------------------------------
# A real tracking server


@pytest.mark.slow
def test_job_logs_to_a_real_mlflow_server_and_a_rerun_is_skipped(mlflow_server, tmp_path):
    """tracking=server: parent and trial runs, metrics and artifacts read back from the server."""
    uri, artifacts = mlflow_server
    args = ["tracking=server", f"tracking.uri={uri}", "tracking.experiment=server",
            "trials.max=2", "seed=0"]
    started = time.monotonic()
    status, out, err = _app([*args, f"hydra.run.dir={tmp_path}/job"])
    elapsed = time.monotonic() - started
    assert status == 0, err
    summary = json.loads((tmp_path / "job" / "summary.json").read_text())
    parents, nested, points = check_job_runs(uri, "server", summary)
    # The artifacts went through the server into its artifact folder, not beside the job.
    assert [p.name for p in artifacts.rglob("*.json")].count("summary.json") == 1
    print(f"\nserver job: {elapsed:.1f} s, {parents} parent, {nested} nested runs, "
          f"{points} metric points")

    status, out, err = _app([*args, f"hydra.run.dir={tmp_path}/again"])
    assert status == 0, err
    parent_id = parent_runs(uri, "server")[0].info.run_id
    skip = [line for line in _lines(out) if line.startswith("skip ")]
    assert len(skip) == 1 and f"{uri}/#/experiments/" in skip[0] and parent_id in skip[0]
    assert len(parent_runs(uri, "server")) == 1
    assert not (tmp_path / "again").exists()


@pytest.mark.parametrize("multirun", [False, True])
def test_unreachable_server_stops_in_seconds_before_any_trial(tmp_path, multirun):
    """Nothing listens on the port: one line naming the URI, exit 2, no folder, no retry loop
    (the line names the job's own /health check, which runs before MLflow's client, whose
    retries would take minutes; asserted by what ended the job, not by a clock)."""
    uri = f"http://127.0.0.1:{free_port()}"
    where = (["-m", f"hydra.sweep.dir={tmp_path}/sweep", "seed=0,1"] if multirun
             else [f"hydra.run.dir={tmp_path}/job"])
    started = time.monotonic()
    status, out, err = _app([*where, "tracking=server", f"tracking.uri={uri}"])
    elapsed = time.monotonic() - started
    assert status == 2, err
    lines = _lines(err)
    assert len(lines) == 1 and uri in lines[0] and "/health" in lines[0], err
    assert "Traceback" not in err and "Warning" not in err
    assert list(tmp_path.iterdir()) == []
    print(f"\nunreachable server ({'multirun' if multirun else 'single run'}): {elapsed:.1f} s")


class _NotMlflow(http.server.BaseHTTPRequestHandler):
    """A web server that is not MLflow: /health answers 404."""

    def do_GET(self) -> None:
        """Answer every path with 404."""
        self.send_error(404)

    def log_message(self, *args: Any) -> None:
        """Keep the test output quiet."""


def test_a_server_that_is_not_mlflow_is_refused_with_one_line():
    """Something answers on the port, but not MLflow's /health: refused, naming what it said."""
    from pipeline.tracking.store import check_server

    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _NotMlflow)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    uri = f"http://127.0.0.1:{httpd.server_address[1]}"
    try:
        with pytest.raises(InputError, match="Not Found") as caught:
            check_server(uri)
    finally:
        httpd.shutdown()
        httpd.server_close()
    message = str(caught.value)
    assert "tracking.uri" in message and uri in message and "\n" not in message


def test_tracking_uri_without_a_scheme_is_refused():
    """A host:port without http:// names the field and shows the expected forms."""
    with pytest.raises(InputError, match=r"tracking.uri = '127.0.0.1:5000'.*http://"):
        compose(["tracking.uri=127.0.0.1:5000"])


# ---------------------------------------------------------------------------------------------
# Interrupted jobs


def _start_paused(args: list[str], point: str, marker: Path) -> subprocess.Popen:
    """Start the Hydra app so that it waits at pause point `point` (see `pipeline.pause`)."""
    return _start(args, env={**ENV, PAUSE_ENV: f"{point}:{marker}"})


def _wait_paused(proc: subprocess.Popen, marker: Path, timeout: float = PAUSED_S) -> None:
    """Wait until the job has written the pause point's marker; fail if it ends first.

    The job (or, for a point of its logging, its tracking worker, a child of the job's
    process) then waits there for a signal, so whatever the test sends the job next arrives at
    that point however slow the machine is.
    """
    deadline = time.monotonic() + timeout
    while not marker.exists():
        if proc.poll() is not None:
            status, _, err = _finish(proc)
            pytest.fail(f"the job ended (status {status}) before {marker.name}:\n{err[-3000:]}")
        if time.monotonic() > deadline:
            os.killpg(proc.pid, signal.SIGKILL)
            _, _, err = _finish(proc)
            pytest.fail(f"no {marker.name} within {timeout} s:\n{err[-3000:]}")
        time.sleep(0.05)
    [pid] = marker.read_text().split()
    assert int(pid) == proc.pid or _parent_pid(int(pid)) == proc.pid


def _parent_pid(pid: int) -> int:
    """The parent process of a running process (Linux's /proc)."""
    stat = Path(f"/proc/{pid}/stat").read_text()
    return int(stat.rsplit(")", 1)[1].split()[1])


def _assert_interrupted(proc: subprocess.Popen, signum: int) -> None:
    """The job ended on the signal: status 128 + signum, one line naming it, no traceback."""
    status, out, err = _finish(proc)
    lines = _lines(err)
    name = signal.Signals(signum).name
    assert status == 128 + signum, err
    assert len(lines) == 1 and lines[0].startswith(f"interrupted by {name}"), err


def test_a_signal_inside_a_deferred_block_arrives_when_it_ends():
    """signals_deferred (staging move, clean-up, marking runs KILLED) finishes, then stops."""
    from pipeline.errors import Interrupted, interruptible, signals_deferred

    finished, before = [], signal.getsignal(signal.SIGTERM)
    with pytest.raises(Interrupted) as caught, interruptible():
        with signals_deferred():
            # raise_signal runs the (deferring) Python handler before it returns, on this thread.
            signal.raise_signal(signal.SIGTERM)
            finished.append(True)
        finished.append(False)  # not reached: Interrupted is raised as the block ends
    assert finished == [True] and caught.value.signum == signal.SIGTERM
    assert signal.getsignal(signal.SIGTERM) is before  # handlers restored


@pytest.mark.parametrize("signum", [signal.SIGTERM,
                                    pytest.param(signal.SIGINT, marks=pytest.mark.slow)])
def test_signal_mid_trial_leaves_no_run_and_no_files(tmp_path, signum):
    """MLflow is written only after the trials: a job stopped after trial 1 leaves nothing."""
    uri = sqlite_uri(tmp_path)
    out = tmp_path / "outputs"
    marker = tmp_path / "trial_done"
    proc = _start_paused([f"hydra.run.dir={out}/job", f"tracking.uri={uri}",
                          "tracking.experiment=sig"], "trial_done", marker)
    _wait_paused(proc, marker)
    assert list(out.glob(".job.staging.*/trials/1/evaluation.json"))  # trial 1 is staged
    proc.send_signal(signum)
    _assert_interrupted(proc, signum)
    assert list(out.iterdir()) == []  # neither the job folder nor its staging folder
    # The tracking worker may or may not have created the store meanwhile (whole, if it did:
    # its creation holds signals back); either way it holds no run.
    assert store_runs(uri, "sig") == []


@pytest.mark.slow
def test_sigterm_while_logging_leaves_runs_killed_and_a_rerun_completes(tmp_path):
    """SIGTERM once the parent run exists: every run ends KILLED or FINISHED, never RUNNING;
    the re-run is not skipped (nothing FINISHED) and leaves one FINISHED parent."""
    uri = sqlite_uri(tmp_path)
    out = tmp_path / "outputs"
    args = [f"tracking.uri={uri}", "tracking.experiment=log", "tracking.rerun=false", "seed=0"]
    marker = tmp_path / "logging"
    proc = _start_paused([f"hydra.run.dir={out}/job", *args], "logging", marker)
    _wait_paused(proc, marker)
    # The job waits between store calls, so this process may read the store now.
    [parent] = parent_runs(uri, "log")
    assert parent.info.status == "RUNNING"
    assert [c.info.status for c in child_runs(uri, "log", parent.info.run_id)] == ["FINISHED"]
    proc.send_signal(signal.SIGTERM)
    _assert_interrupted(proc, signal.SIGTERM)
    runs = store_runs(uri, "log")
    assert {r.info.status for r in runs} <= {"KILLED", "FINISHED"}
    assert [r.info.status for r in parent_runs(uri, "log")] == ["KILLED"]
    assert list(out.iterdir()) == []

    status, _, err = _app([f"hydra.run.dir={out}/again", *args])
    assert status == 0, err
    assert sorted(r.info.status for r in parent_runs(uri, "log")) == ["FINISHED", "KILLED"]


@pytest.mark.slow
def test_kill_9_of_a_sweep_leaves_a_staging_folder_that_its_rerun_removes(tmp_path):
    """SIGKILL runs no clean-up: the job's staging folder stays, hidden, in the sweep folder;
    the same sweep run again into that folder removes it and completes."""
    sweep = tmp_path / "sweep"
    args = ["-m", f"hydra.sweep.dir={sweep}", "tracking=off", "seed=0"]
    marker = tmp_path / "trial_done"
    proc = _start_paused(args, "trial_done", marker)
    _wait_paused(proc, marker)
    os.killpg(proc.pid, signal.SIGKILL)
    _finish(proc)
    [stale] = sweep.glob(".0_*.staging.*")
    assert (stale / "trials" / "1" / "evaluation.json").exists()
    status, out, err = _app(args)
    assert status == 0 and "success on trial" in out, err
    assert not list(sweep.glob(".*.staging.*"))
    [job] = sweep.glob("0_*")
    assert (job / "summary.json").exists()


# ---------------------------------------------------------------------------------------------
# Re-running a sweep


@pytest.mark.slow
def test_rerun_of_a_sweep_runs_only_the_missing_jobs(tmp_path):
    """Seed 0 finished; the sweep seed=0,1 skips it (one line, where it is) and runs seed 1."""
    uri = sqlite_uri(tmp_path)
    args = [f"tracking.uri={uri}", "tracking.experiment=rerun", "tracking.rerun=false",
            "trials.max=1"]
    status, _, err = _app(["-m", f"hydra.sweep.dir={tmp_path}/first", *args, "seed=0"])
    assert status == 0, err
    [first] = parent_runs(uri, "rerun")
    status, out, err = _app(["-m", f"hydra.sweep.dir={tmp_path}/second", *args, "seed=0,1"])
    assert status == 0, err
    skips = [line for line in _lines(out) if line.startswith("skip ")]
    assert len(skips) == 1 and "seed0" in skips[0] and first.info.run_id in skips[0], out
    assert str(next((tmp_path / "first").glob("0_*"))) in skips[0]  # the earlier job folder
    parents = parent_runs(uri, "rerun")
    assert sorted(p.data.tags["seed"] for p in parents) == ["0", "1"]
    assert {p.info.status for p in parents} == {"FINISHED"}
    assert [p.name[:2] for p in (tmp_path / "second").glob("*_*")] == ["1_"]


def test_a_run_of_other_code_is_not_reused(tmp_path):
    """The same config finished with other code (code_digest tag) runs again: no skip line."""
    uri = sqlite_uri(tmp_path)
    args = [f"tracking.uri={uri}", "tracking.experiment=code", "tracking.rerun=false",
            "trials.max=1"]
    status, _, err = _app([f"hydra.run.dir={tmp_path}/first", *args])
    assert status == 0, err
    [first] = parent_runs(uri, "code")
    mlflow_client(uri).set_tag(first.info.run_id, "code_digest", "0123456789abcdef")
    status, out, err = _app([f"hydra.run.dir={tmp_path}/second", *args])
    assert status == 0, err
    assert not [line for line in _lines(out) if line.startswith("skip ")], out
    assert len(parent_runs(uri, "code")) == 2


@pytest.mark.slow
def test_dvc_report_stage_logs_a_config_once(tmp_path):
    """`python -m pipeline.dvc_report` twice on the same outputs: one parent run."""
    from pipeline.steps.loop import run_trials

    uri = sqlite_uri(tmp_path)
    config = compose(["trials.max=1", f"tracking.uri={uri}", "tracking.experiment=dvc",
                      "tracking.rerun=false"])
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(config.as_dict(), sort_keys=False))
    run_trials(config, tmp_path / "outputs")
    status, out, err = _app([], "pipeline.dvc_report", tmp_path)
    assert status == 0, err
    assert not [line for line in _lines(out) if line.startswith("skip ")]
    status, out, err = _app([], "pipeline.dvc_report", tmp_path)
    assert status == 0, err
    skips = [line for line in _lines(out) if line.startswith("skip ")]
    assert len(skips) == 1 and str(tmp_path / "outputs") in skips[0], out
    summary = json.loads((tmp_path / "outputs" / "summary.json").read_text())
    check_job_runs(uri, "dvc", summary)


# ---------------------------------------------------------------------------------------------
# Parallel safety


@pytest.mark.slow
def test_eight_joblib_workers_on_one_fresh_sqlite_store_lose_nothing(tmp_path):
    """8 workers, 8 seeds, one new SQLite store: every run, metric point and artifact is there,
    and the store was created once, before the workers started."""
    uri = sqlite_uri(tmp_path)
    started = time.monotonic()
    status, out, err = _app([
        "-m", f"hydra.sweep.dir={tmp_path}/sweep", "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=8", f"tracking.uri={uri}", "tracking.experiment=par",
        "trials.max=2", "seed=0,1,2,3,4,5,6,7",
    ])
    elapsed = time.monotonic() - started
    assert status == 0, err
    assert (out + err).count("Creating initial MLflow database tables") == 1
    assert "UserWarning" not in err  # a failing Hydra callback is only a warning
    summaries = [json.loads(p.read_text()) for p in (tmp_path / "sweep").glob("*/summary.json")]
    assert sorted(s["config"]["seed"] for s in summaries) == list(range(8))
    counts = [check_job_runs(uri, "par", s) for s in summaries]
    parents, nested, points = (sum(c) for c in zip(*counts, strict=True))
    assert parents == len(parent_runs(uri, "par")) == 8
    assert nested + parents == len(store_runs(uri, "par"))
    print(f"\n8 workers: {elapsed:.0f} s, {parents} parent runs, {nested} nested runs, "
          f"{points} metric points")
