"""Running the app as users do (real processes), and what two runs must agree on.

Shared by tests/test_determinism.py, tests/test_launchers.py and the DVC tests.
"""

from __future__ import annotations

import copy
import json
import os
import signal
import socket
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from pipeline.project import PROJECT_ROOT

# The entries of summary.json that may differ between runs of one experiment, and only these:
# the tracking settings say where results are logged (the trial loop never reads them) and the
# config digest hashes them. summary.json holds no paths, timestamps or run ids.
NOT_COMPARED = ("config.tracking", "config_digest")


BIN = Path(sys.executable).parent


def dvc(project: Path, *args: str) -> str:
    """Run `dvc ARGS` in `project`; its output, failing the test with it on an error."""
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}",
           "DVC_NO_ANALYTICS": "1", "MPLBACKEND": "Agg"}
    done = subprocess.run([str(BIN / "dvc"), *args], cwd=project, env=env, capture_output=True,
                          text=True)
    assert done.returncode == 0, f"dvc {' '.join(args)}:\n{done.stdout}\n{done.stderr}"
    return done.stdout


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def numbers(summary: dict) -> dict:
    """summary.json without the entries in NOT_COMPARED: what identical runs agree on exactly."""
    kept = copy.deepcopy(summary)
    for dotted in NOT_COMPARED:
        *parents, leaf = dotted.split(".")
        node = kept
        for key in parents:
            node = node[key]
        del node[leaf]
    return kept


def read_summary(folder: Path) -> dict:
    """The summary.json of a job folder."""
    return json.loads((Path(folder) / "summary.json").read_text())


def sweep_summaries(sweep_dir: Path) -> dict[int, dict]:
    """The summaries of a multirun's jobs, by seed."""
    summaries = [read_summary(p.parent) for p in Path(sweep_dir).glob("*/summary.json")]
    return {s["config"]["seed"]: s for s in summaries}


@dataclass
class Run:
    """A process started by a test, in its own process group, its output in a log file."""

    name: str
    process: subprocess.Popen
    log: Path

    def finish(self, timeout_s: float = 600) -> None:
        """Wait for the process; fail with the end of its log unless it exited with status 0."""
        status = self.process.wait(timeout=timeout_s)
        if status != 0:
            tail = self.log.read_text()[-3000:]
            raise AssertionError(f"{self.name} exited with status {status}:\n{tail}")


class Processes:
    """The processes a test starts; `stop_all` kills those still running."""

    def __init__(self, logs: Path) -> None:
        self.logs = Path(logs)
        self.runs: list[Run] = []

    def start(self, name: str, command: list[str], cwd: Path = PROJECT_ROOT,
              env: dict[str, str] | None = None) -> Run:
        """Start `command` in `cwd` with extra environment variables `env`."""
        self.logs.mkdir(parents=True, exist_ok=True)
        log = self.logs / f"{name}.log"
        with open(log, "w") as handle:
            process = subprocess.Popen(command, cwd=cwd, env={**os.environ, **(env or {})},
                                       stdout=handle, stderr=subprocess.STDOUT,
                                       start_new_session=True)
        run = Run(name, process, log)
        self.runs.append(run)
        return run

    def app(self, name: str, args: list[str], env: dict[str, str] | None = None) -> Run:
        """Start the Hydra app, `python -m pipeline.run ARGS`, from the project root."""
        return self.start(name, [sys.executable, "-m", "pipeline.run", *args], env=env)

    def stop_all(self) -> None:
        """Kill the process groups of runs still going (after a failed or interrupted test)."""
        for run in self.runs:
            if run.process.poll() is None:
                os.killpg(run.process.pid, signal.SIGKILL)
                run.process.wait()


@contextmanager
def processes(logs: Path) -> Iterator[Processes]:
    """Processes that are killed, if still running, when the block ends."""
    group = Processes(logs)
    try:
        yield group
    finally:
        group.stop_all()
