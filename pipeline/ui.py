"""`python -m pipeline.ui` (`make ui`): the MLflow UI over the project's store, wherever it is now.

A SQLite store keeps each experiment's and each run's artifact location as an absolute
`file://` URI, so a copied or moved `outputs/` folder would show no artifacts. This command
first points every location inside an `mlartifacts/` folder at the `mlartifacts/` beside the
store as it is now, then starts `mlflow server` over the store and prints the URL of the
experiment's runs view once the server answers. Ctrl-C stops the server.

It listens on 127.0.0.1 unless `--host` says otherwise (`make ui HOST=0.0.0.0`): the server
has no login, so anyone who reaches the port can read and delete runs; docs/tracking.md shows
the `ssh -L` way instead. Bound wider, the server accepts the Host headers MLflow accepts by
default (localhost, private addresses) and this machine's own names and addresses.
"""

from __future__ import annotations

import argparse
import errno
import os
import signal
import socket
import sqlite3
import subprocess
import sys
import time
from pathlib import Path, PurePosixPath
from urllib.parse import urlparse
from urllib.request import url2pathname

from pipeline.config import compose
from pipeline.errors import exit_on_input_error, interruptible
from pipeline.project import PROJECT_ROOT
from pipeline.tracking.store import check_server, default_store, sqlite_path
from stages.errors import InputError

ARTIFACTS = "mlartifacts"  # the artifact folder beside the store (pipeline.tracking.store)
HOST = "127.0.0.1"  # the default: the UI is for this machine's user
WILDCARDS = ("0.0.0.0", "::")  # every interface
START_TIMEOUT_S = 120.0  # the server answers in about 12 s on a 2-core machine
STOP_WAIT_S = 10.0  # a server with no open connection ends in about a second


def moved(location: str, artifacts: Path) -> str | None:
    """`location` re-rooted at `artifacts` if it is a local path inside an `mlartifacts/`
    folder, else None (an object store, a server's `mlflow-artifacts:`, another folder)."""
    parsed = urlparse(location)
    if parsed.scheme not in ("", "file"):
        return None
    path = PurePosixPath(url2pathname(parsed.path) if parsed.scheme else location)
    parts = path.parts
    if ARTIFACTS not in parts:
        return None
    inside = parts[len(parts) - 1 - parts[::-1].index(ARTIFACTS) + 1:]
    return artifacts.joinpath(*inside).as_uri()


def relocate(db: Path) -> int:
    """Point the store's artifact locations at the `mlartifacts/` beside `db`; return how many
    experiments and runs changed. MLflow has no call that changes a location, hence SQL on its
    `experiments` and `runs` tables (their columns are those of every MLflow since 1.0)."""
    artifacts = (db.parent / ARTIFACTS).resolve()
    changed = 0
    with sqlite3.connect(db) as connection:
        for table, key, column in (("experiments", "experiment_id", "artifact_location"),
                                   ("runs", "run_uuid", "artifact_uri")):
            rows = connection.execute(f"SELECT {key}, {column} FROM {table}").fetchall()
            for row_id, location in rows:
                new = moved(location or "", artifacts)
                if new is not None and new != location:
                    connection.execute(f"UPDATE {table} SET {column} = ? WHERE {key} = ?",
                                       (new, row_id))
                    changed += 1
    return changed


def experiment_id(db: Path, name: str) -> str | None:
    """The id of the active experiment `name` in the store, None if it has none."""
    with sqlite3.connect(db) as connection:
        row = connection.execute("SELECT experiment_id FROM experiments WHERE name = ? AND "
                                 "lifecycle_stage = 'active'", (name,)).fetchone()
    return None if row is None else str(row[0])


def runs_url(base: str, experiment: str | None) -> str:
    """The UI page of the experiment's runs (the experiments list without one)."""
    if experiment is None:
        return f"{base}/#/experiments"
    return f"{base}/#/experiments/{experiment}/runs?workflowType=machine_learning"


def url_host(host: str) -> str:
    """`host` as a URL writes it (an IPv6 address in brackets)."""
    return f"[{host}]" if ":" in host else host


def machine_name() -> str:
    """The name other machines reach this one by: its fully qualified name where it has one."""
    fqdn, name = socket.getfqdn(), socket.gethostname()
    return fqdn if "." in fqdn and not fqdn.startswith("localhost") else name


def allowed_hosts(host: str, port: int, extra: tuple[str, ...] = ()) -> list[str] | None:
    """The Host headers the server accepts bound to `host`: None (MLflow's default) on
    127.0.0.1, else MLflow's default and the names and addresses the machine is reached by;
    `extra` as well."""
    if host == HOST and not extra:
        return None
    # MLflow's own list, imported only here: importing mlflow costs the default UI a second
    from mlflow.server.security_utils import get_default_allowed_hosts

    names = {host} if host != HOST else set()
    if host in WILDCARDS:
        name = socket.gethostname()
        try:
            addresses = socket.gethostbyname_ex(name)[2]
        except OSError:  # a name without an address in DNS or /etc/hosts
            addresses = []
        names = {name, machine_name(), *addresses}
    own = sorted(f"{url_host(n)}{end}" for n in names for end in ("", f":{port}"))
    return [*get_default_allowed_hosts(), *own, *extra]


def _listen_problem(host: str, port: int) -> str | None:
    """Why the server could not listen on host:port (in use, no such address), None if it can."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((host, port))
        except OSError as error:
            if error.errno == errno.EADDRINUSE:
                return (f"--port {port}: {url_host(host)}:{port} is in use (expected a free port, "
                        f"e.g. `make ui PORT={port + 1}`)")
            return (f"--host {host}: cannot listen there ({error.strerror or error}; expected an "
                    "address of this machine, 127.0.0.1 or 0.0.0.0)")
    return None


def _wait_until_healthy(base: str, server: subprocess.Popen) -> None:
    """Return once the server answers /health; raise if it exits or never answers."""
    deadline = time.monotonic() + START_TIMEOUT_S
    while time.monotonic() < deadline:
        if server.poll() is not None:
            raise InputError(f"mlflow server exited with status {server.returncode} before "
                             "answering (its output is above)")
        try:
            check_server(base, timeout_s=2.0)
            return
        except InputError:  # not answering OK yet
            pass
        time.sleep(0.5)  # polling a server that is starting: it cannot tell us when it is up
    raise InputError(f"mlflow server did not answer {base}/health in {START_TIMEOUT_S:.0f} s")


def serve(outputs: Path, experiment: str, port: int, host: str = HOST,
          also_allowed: tuple[str, ...] = ()) -> int:
    """Relocate the store in `outputs`, serve it on host:port until stopped (accepting the Host
    headers `also_allowed` too); the exit status."""
    db = Path(outputs) / "mlflow.db"
    if not db.is_file():
        raise InputError(f"{db}: no MLflow store (expected one written by `make repro` or a "
                         "job with tracking on)")
    if problem := _listen_problem(host, port):
        raise InputError(problem)
    changed = relocate(db)
    if changed:
        print(f"pointed {changed} artifact locations at {(db.parent / ARTIFACTS).resolve()}")
    command = [sys.executable, "-m", "mlflow", "server", "--backend-store-uri",
               f"sqlite:///{db.resolve()}", "--artifacts-destination",
               str((db.parent / ARTIFACTS).resolve()), "--host", host, "--port", str(port),
               "--workers", "1"]
    allowed = allowed_hosts(host, port, also_allowed)
    if allowed is not None:
        command += ["--allowed-hosts", ",".join(allowed)]
    if host != HOST:
        print(f"listening on {url_host(host)}:{port}: whoever reaches it can read and delete "
              "runs, with no login (docs/tracking.md: `ssh -L` keeps it on 127.0.0.1)")
    # the server's own check goes to an address it listens on; the URL printed, to one a
    # browser elsewhere can use
    local = {"0.0.0.0": "127.0.0.1", "::": "::1"}.get(host, host)
    shown = machine_name() if host in WILDCARDS else host
    server = subprocess.Popen(command, start_new_session=True)
    try:
        _wait_until_healthy(f"http://{url_host(local)}:{port}", server)
        base = f"http://{url_host(shown)}:{port}"
        print(f"MLflow UI: {runs_url(base, experiment_id(db, experiment))}  (Ctrl-C stops it)",
              flush=True)
        return server.wait()
    except KeyboardInterrupt:
        return 0
    finally:
        _stop(server)


def _stop(server: subprocess.Popen) -> None:
    """End the server's whole process group (its uvicorn workers too): SIGTERM, then SIGKILL
    if it has not ended in STOP_WAIT_S (uvicorn may wait on a browser's open connection)."""
    if server.poll() is not None:
        return
    os.killpg(server.pid, signal.SIGTERM)
    try:
        server.wait(timeout=STOP_WAIT_S)
    except subprocess.TimeoutExpired:
        os.killpg(server.pid, signal.SIGKILL)
        server.wait()


@exit_on_input_error
@interruptible()
def main(argv: list[str] | None = None) -> int:
    """Parse the arguments and serve; SIGINT and SIGTERM stop the server."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.ui", description=__doc__.split(
        "\n", 1)[0])
    parser.add_argument("--outputs", type=Path, default=None,
                        help="the outputs folder holding mlflow.db (default: the project's)")
    parser.add_argument("--experiment", default=None,
                        help="the experiment to open (default: the config's tracking.experiment)")
    parser.add_argument("--host", default=HOST,
                        help="the address to listen on (default: 127.0.0.1, this machine only; "
                             "0.0.0.0: every interface, without a login)")
    parser.add_argument("--port", type=int, default=5000,
                        help="the port (default: mlflow server's own, 5000)")
    parser.add_argument("--allowed-hosts", default="",
                        help="more Host headers to accept, comma-separated (e.g. a proxy's "
                             "name:port), beyond localhost, private addresses and this "
                             "machine's names")
    args = parser.parse_args(argv)
    outputs = args.outputs or sqlite_path(default_store(PROJECT_ROOT)[0]).parent
    experiment = args.experiment or compose().tracking.experiment
    also = tuple(h.strip() for h in args.allowed_hosts.split(",") if h.strip())
    return serve(outputs, experiment, args.port, args.host, also)


if __name__ == "__main__":
    sys.exit(main())
