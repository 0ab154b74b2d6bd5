"""The test-only pause hook (`pipeline.pause`): a no-op unless its point is named, else it
writes the marker and waits for a signal (checked in a subprocess, so this test cannot hang)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pipeline.pause import PAUSE_ENV, pause_point
from pipeline.project import PROJECT_ROOT

WAIT_S = 120  # starting Python and importing the hook takes well under a second when idle

# The paused child: SIGUSR1's handler only writes a file (the wait goes on), SIGTERM inside
# interruptible() raises Interrupted out of the wait; "returned" would mean it did not wait.
CHILD = """
import signal, sys
from pathlib import Path
from pipeline.errors import Interrupted, interruptible
from pipeline.pause import pause_point

signal.signal(signal.SIGUSR1, lambda signum, frame: Path(sys.argv[1]).write_text("usr1"))
try:
    with interruptible():
        pause_point("here")
    print("returned")
except Interrupted as stop:
    print("interrupted by", signal.Signals(stop.signum).name)
"""


def _wait_for_file(path: Path, proc: subprocess.Popen) -> None:
    """Wait until `path` exists; fail with the child's stderr if it ends or time runs out."""
    deadline = time.monotonic() + WAIT_S
    while not path.exists():
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            _, err = proc.communicate()
            pytest.fail(f"no {path.name} (status {proc.returncode}):\n{err[-3000:]}")
        time.sleep(0.02)


def test_unset_or_other_point_returns_at_once(monkeypatch, tmp_path):
    """Without the variable, or naming another point, the hook returns and writes nothing."""
    marker = tmp_path / "marker"
    monkeypatch.delenv(PAUSE_ENV, raising=False)
    pause_point("here")
    monkeypatch.setenv(PAUSE_ENV, f"elsewhere:{marker}")
    pause_point("here")
    monkeypatch.setenv(PAUSE_ENV, "here")  # no marker file named: not a pause
    pause_point("here")
    assert list(tmp_path.iterdir()) == []


def test_named_point_writes_the_marker_and_waits_for_a_signal(tmp_path):
    """At its point the hook writes the pid to the marker, outlasts a handler that does not
    raise, and leaves only when a signal's handler raises (SIGTERM in interruptible())."""
    marker, usr1 = tmp_path / "pau:sed", tmp_path / "usr1"  # a ':' in the marker's path too
    proc = subprocess.Popen([sys.executable, "-c", CHILD, str(usr1)], cwd=PROJECT_ROOT,
                            env={**os.environ, PAUSE_ENV: f"here:{marker}"},
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        _wait_for_file(marker, proc)
        assert marker.read_text().split() == [str(proc.pid)]
        assert sorted(p.name for p in tmp_path.iterdir()) == [marker.name]  # renamed into place
        proc.send_signal(signal.SIGUSR1)
        _wait_for_file(usr1, proc)
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=WAIT_S)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
    assert (proc.returncode, out.splitlines()) == (0, ["interrupted by SIGTERM"]), err
