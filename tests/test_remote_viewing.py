"""Viewing runs from another machine: `make ui HOST=... PORT=...` and the Rerun web viewer
that docs/tracking.md shows (`rerun --serve-web`), as real processes on real ports.

Other addresses of the loopback network (127.0.0.2) stand in for a wider interface: a server
bound to one of them answers there and refuses 127.0.0.1, without exposing anything.
"""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest
from mlflow_runs import started_ui
from runs import free_port

from pipeline.project import PROJECT_ROOT
from pipeline.tracking.store import ensure_store
from pipeline.ui import allowed_hosts

RERUN = Path(sys.executable).with_name("rerun")
ELSEWHERE = "127.0.0.2"


def _make_ui(*args: str, env: dict[str, str] | None = None) -> str:
    """The command `make ui ARGS` runs (make -n: nothing is run; --no-print-directory: under
    `make test`, a nested make would otherwise end with "Leaving directory")."""
    done = subprocess.run(["make", "-n", "--no-print-directory", "ui", *args], cwd=PROJECT_ROOT,
                          capture_output=True, text=True, env=env, check=True)
    return done.stdout.strip().splitlines()[-1]


def test_make_ui_takes_host_and_port_from_its_command_line_only():
    """127.0.0.1 unless `make ui HOST=...` says otherwise: an exported HOST never widens it."""
    assert _make_ui().endswith("-m pipeline.ui --host 127.0.0.1 --port 5000")
    assert _make_ui("HOST=0.0.0.0", "PORT=5050").endswith("--host 0.0.0.0 --port 5050")
    widened = {**os.environ, "HOST": "0.0.0.0", "PORT": "5001"}
    assert _make_ui(env=widened).endswith("--host 127.0.0.1 --port 5001")


def test_a_wider_ui_accepts_this_machines_names_as_well_as_mlflows_default():
    assert allowed_hosts("127.0.0.1", 5000) is None  # mlflow server's own default
    wide = allowed_hosts("0.0.0.0", 5050)
    name = socket.gethostname()
    assert {"localhost", "127.0.0.1:*", "10.*", name, f"{name}:5050"} <= set(wide)
    assert {ELSEWHERE, f"{ELSEWHERE}:5050"} <= set(allowed_hosts(ELSEWHERE, 5050))
    assert allowed_hosts("127.0.0.1", 5000, ("proxy.lab:443",))[-1] == "proxy.lab:443"


def test_an_address_the_machine_lacks_is_one_line_exit_2(tmp_path):
    (tmp_path / "mlflow.db").write_bytes(b"")
    result = subprocess.run([sys.executable, "-m", "pipeline.ui", "--outputs", str(tmp_path),
                             "--experiment", "x", "--host", "203.0.113.7"], cwd=PROJECT_ROOT,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.strip().count("\n") == 0
    assert "--host 203.0.113.7: cannot listen there" in result.stderr


def _status(url: str, host_header: str | None = None) -> int:
    """The HTTP status of a GET (the Host header set if given)."""
    request = urllib.request.Request(url, headers={"Host": host_header} if host_header else {})
    try:
        with urllib.request.urlopen(request, timeout=30) as response:
            return response.status
    except urllib.error.HTTPError as error:
        return error.code


@pytest.mark.slow
def test_the_ui_listens_on_the_host_it_is_given_and_accepts_its_name(tmp_path):
    outputs = tmp_path / "outputs"
    ensure_store(f"sqlite:///{outputs / 'mlflow.db'}", "remote", str(outputs / "mlartifacts"))
    port = free_port()
    ui, printed = started_ui(["--outputs", str(outputs), "--experiment", "remote",
                              "--host", ELSEWHERE, "--port", str(port)])
    try:
        assert printed[0].startswith(f"listening on {ELSEWHERE}:{port}: whoever reaches it")
        base = f"http://{ELSEWHERE}:{port}"
        assert printed[-1].startswith(f"MLflow UI: {base}/#/experiments/"), printed
        api = f"{base}/ajax-api/2.0/mlflow/experiments/search?max_results=5"
        assert _status(api) == 200  # Host: 127.0.0.2:PORT, this machine's own address
        assert _status(api, "evil.example") == 403  # MLflow's DNS-rebinding guard stays on
        with pytest.raises(urllib.error.URLError):  # nothing listens on 127.0.0.1
            urllib.request.urlopen(f"http://127.0.0.1:{port}/health", timeout=5)
    finally:
        ui.send_signal(signal.SIGTERM)
        ui.wait(timeout=60)
    assert ui.returncode == 0


def test_the_rerun_web_viewer_serves_a_recording_on_the_ports_the_docs_forward(tmp_path):
    """`rerun --serve-web --bind 127.0.0.1 --port G --web-viewer-port W FILE.rrd`: the viewer's
    page on W and the recording's gRPC proxy on G, both on 127.0.0.1 only."""
    import rerun as rr

    recording = tmp_path / "tiny.rrd"
    rec = rr.RecordingStream("swingup")
    rec.save(recording)
    rec.log("x", rr.Scalars(1.0))
    rec.flush()
    grpc, web = free_port(), free_port()
    log = tmp_path / "rerun.log"
    with open(log, "w") as out:
        viewer = subprocess.Popen([str(RERUN), "--serve-web", "--bind", "127.0.0.1", "--port",
                                   str(grpc), "--web-viewer-port", str(web), str(recording)],
                                  stdout=out, stderr=out, stdin=subprocess.DEVNULL,
                                  start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while not (found := re.search(r"connect at (http://\S+)", log.read_text())):
            assert viewer.poll() is None and time.monotonic() < deadline, log.read_text()
            time.sleep(0.2)
        assert found.group(1).startswith(f"http://127.0.0.1:{web}?url=rerun%2Bhttp%3A%2F%2F"
                                         f"localhost%3A{grpc}%2Fproxy")
        with urllib.request.urlopen(f"http://127.0.0.1:{web}/", timeout=30) as page:
            assert b"<title>Rerun Viewer</title>" in page.read()
        assert _status(f"http://127.0.0.1:{grpc}/proxy") == 400  # a gRPC server, not a page
        with pytest.raises(urllib.error.URLError):
            urllib.request.urlopen(f"http://{ELSEWHERE}:{web}/", timeout=5)
    finally:
        os.killpg(viewer.pid, signal.SIGTERM)
        viewer.wait(timeout=60)
