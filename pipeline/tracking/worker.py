"""A job's tracking in a second process, started with the job so that it costs little time.

MLflow and Rerun take seconds to import and a SQLite store about a second to open: the worker
does that, and looks for an earlier FINISHED run of the config, while the job's trials run in
the job's process (2 cores: both at once). When the trials and figures are done it writes the
Rerun recordings and logs the MLflow runs, and the job moves its folder into place after it.

The protocol is one JSON line per message on the worker's stdin and stdout: the job sends its
tracking settings, the worker answers with its verdict (`ready`, `skip` with the line to print,
or `error` with an InputError's line); the job then sends its staging folder and the worker
answers `done` (or `error`). SIGINT and SIGTERM stop the worker as they stop a job: runs being
logged end KILLED; the job sends SIGTERM to a worker it leaves behind. A sweep's job does the
same work in its own process instead (`InProcessTracking`), which imports MLflow once for all
the jobs it runs.
"""

from __future__ import annotations

import dataclasses
import json
import os
import selectors
import subprocess
import sys
import traceback
from pathlib import Path
from typing import IO, Any

from pipeline import io
from pipeline.config import Config, TrackingConfig
from pipeline.errors import Interrupted, interruptible, signals_deferred
from pipeline.project import PROJECT_ROOT, code_digest
from pipeline.steps import layout
from pipeline.tracking.store import (
    check_server,
    default_store,
    ensure_store,
    finished_run,
    run_location,
)
from stages.errors import InputError

READY, SKIP, ERROR, CRASH, DONE = "ready", "skip", "error", "crash", "done"
STOP_WAIT_S = 30.0  # a stopped worker marks its runs KILLED in well under this


class Skipped(Exception):
    """The config already FINISHED with this code: the job stops, `line` says where."""

    def __init__(self, line: str) -> None:
        super().__init__(line)
        self.line = line


def tracking_uri(tracking: TrackingConfig) -> tuple[str, str | None]:
    """The MLflow tracking URI and artifact root for these tracking settings."""
    if tracking.uri:
        return tracking.uri, None
    return default_store(PROJECT_ROOT)


def store_verdict(tracking: TrackingConfig, digest: str, name: str) -> str | None:
    """Check (server) or create the tracking store; a skip line if this config already finished.

    Imports MLflow (seconds): called by the worker, and by a job's report without one (DVC).
    """
    uri, artifacts = tracking_uri(tracking)
    with signals_deferred():  # a store is created whole or not at all, whenever a job stops
        ensure_store(uri, tracking.experiment, artifacts)
    if not tracking.skip_finished:
        return None
    run = finished_run(uri, tracking.experiment, digest, code_digest())
    if run is None:
        return None
    return (f"skip {name}: config {digest} already FINISHED with this code in experiment "
            f"{tracking.experiment!r} ({run_location(run, uri)})")


def log_finished_job(tracking: TrackingConfig, job: Path, ran: list[int],
                     job_dir: Path | None) -> None:
    """Rerun recordings and MLflow runs of a finished job in `job` (ending up at `job_dir`)."""
    # Loaded where the job is logged, not in the job's process: MLflow and Rerun, 1.8 s.
    from pipeline.tracking.recording import write_recordings
    from pipeline.tracking.runs import log_job

    uri, _ = tracking_uri(tracking)
    check_server(uri)  # again: the server may have gone while the trials ran
    rrd = write_recordings(job, ran) if tracking.rerun else None
    log_job(io.read_json(job / layout.SUMMARY), job, uri, tracking.experiment, rrd, job_dir)


class TrackingWorker:
    """The job's handle on its worker process: start it, ask its verdict, have it log."""

    def __init__(self, config: Config) -> None:
        """Start the worker for this config's tracking (the store is checked meanwhile)."""
        self.tracking = config.tracking
        self.verdict: dict[str, Any] | None = None
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(
            filter(None, [str(PROJECT_ROOT), os.environ.get("PYTHONPATH")]))}
        self.process = subprocess.Popen(
            [sys.executable, "-m", "pipeline.tracking.worker"], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, text=True, env=env, cwd=Path.cwd())
        self._send({"tracking": dataclasses.asdict(config.tracking),
                    "digest": config.digest(), "name": config.job_name()})

    def _send(self, message: dict[str, Any]) -> None:
        """One message to the worker."""
        assert self.process.stdin is not None
        self.process.stdin.write(json.dumps(message) + "\n")
        self.process.stdin.flush()

    def _receive(self) -> dict[str, Any]:
        """The worker's next message (waits for it); its crash or exit as an error."""
        assert self.process.stdout is not None
        line = self.process.stdout.readline()
        if not line:
            status = self.process.wait()
            raise RuntimeError(f"the tracking worker exited with status {status}")
        message = json.loads(line)
        if message["status"] == CRASH:
            raise RuntimeError(f"the tracking worker failed:\n{message['traceback']}")
        if message["status"] == ERROR:
            raise InputError(message["message"])
        return message

    def poll(self) -> None:
        """Act on the verdict if it has come (a skip or a store error stops the job), else
        return at once: called between the job's steps."""
        if self.verdict is None and _readable(self.process.stdout):
            self.verdict = self._receive()
        self._act()

    def ready(self) -> None:
        """Wait for the verdict and act on it."""
        if self.verdict is None:
            self.verdict = self._receive()
        self._act()

    def _act(self) -> None:
        """Raise Skipped on a skip verdict."""
        if self.verdict is not None and self.verdict["status"] == SKIP:
            raise Skipped(self.verdict["line"])

    def log(self, job: Path, ran: list[int], job_dir: Path) -> None:
        """Have the worker record and log the finished job in `job`; wait until it has."""
        self.ready()
        self._send({"job": str(job), "ran": ran, "job_dir": str(job_dir)})
        message = self._receive()
        assert message["status"] == DONE, message
        self.process.wait()

    def stop(self) -> None:
        """End the worker if it still runs: SIGTERM (its runs end KILLED), then wait."""
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=STOP_WAIT_S)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        for pipe in (self.process.stdin, self.process.stdout):
            if pipe is not None:
                pipe.close()

    def __enter__(self) -> TrackingWorker:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.stop()


class InProcessTracking:
    """The worker's part done in the job's own process: for a sweep's jobs, whose process
    imports MLflow once for all the jobs it runs (a worker per job would import it each time).
    The store is checked, and a finished config skipped, before any trial."""

    def __init__(self, config: Config) -> None:
        """Check or create the store now; remember the skip line, if any."""
        self.tracking = config.tracking
        self.skip = store_verdict(config.tracking, config.digest(), config.job_name())

    def ready(self) -> None:
        """Raise Skipped if this config already finished."""
        if self.skip:
            raise Skipped(self.skip)

    poll = ready

    def log(self, job: Path, ran: list[int], job_dir: Path) -> None:
        """Record and log the finished job in `job`."""
        log_finished_job(self.tracking, job, ran, job_dir)


def _readable(pipe: IO[str] | None) -> bool:
    """Whether a line (or the end) is waiting on the pipe, without blocking."""
    if pipe is None:
        return False
    with selectors.DefaultSelector() as selector:
        selector.register(pipe, selectors.EVENT_READ)
        return bool(selector.select(timeout=0))


def _protocol() -> IO[str]:
    """The pipe to the job, apart from stdout: whatever the libraries print goes to stderr."""
    pipe = os.fdopen(os.dup(sys.stdout.fileno()), "w")
    sys.stdout.flush()
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())
    return pipe


def _reply(pipe: IO[str], message: dict[str, Any]) -> None:
    """One message to the job."""
    pipe.write(json.dumps(message) + "\n")
    pipe.flush()


def serve(pipe: IO[str]) -> int:
    """The worker process: the verdict, then the logging of the job the job sends."""
    request = json.loads(sys.stdin.readline())
    tracking = TrackingConfig(**request["tracking"])
    skip = store_verdict(tracking, request["digest"], request["name"])
    _reply(pipe, {"status": SKIP, "line": skip} if skip else {"status": READY})
    if skip:
        return 0
    # While the job still works: what the logging imports (Rerun, 0.4 s).
    import rerun  # noqa: F401

    line = sys.stdin.readline()
    if not line:  # the job ended without logging (it failed or was stopped)
        return 0
    job = json.loads(line)
    log_finished_job(tracking, Path(job["job"]), job["ran"], Path(job["job_dir"]))
    _reply(pipe, {"status": DONE})
    return 0


def main() -> int:
    """Serve one job; errors go to the job as messages, signals end the worker quietly."""
    pipe = _protocol()
    try:
        with interruptible():
            return serve(pipe)
    except InputError as error:
        _reply(pipe, {"status": ERROR, "message": str(error)})
        return 2
    except Interrupted as stop:
        return 128 + stop.signum
    except Exception:  # noqa: BLE001 (a bug: the job reports it with this traceback)
        _reply(pipe, {"status": CRASH, "traceback": traceback.format_exc()})
        return 1


if __name__ == "__main__":
    sys.exit(main())
