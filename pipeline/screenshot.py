"""PNG screenshots of local web UIs (the Rerun web viewer, the MLflow UI) by headless Chromium.

Chromium is driven over its DevTools pipe (`--remote-debugging-pipe`, null-terminated JSON on
file descriptors 3 and 4), so the page is shot after `wait_s` seconds of real time: the
`--screenshot` switch shoots when *virtual* time runs out, before the Rerun viewer's
WebAssembly has compiled. Every process started here runs in its own process group and is
killed with it. `python -m pipeline.screenshot outputs/swingup.rrd docs/rerun.png --colors 256`
shoots a recording; `python -m pipeline.screenshot URL docs/mlflow-runs.png --colors 256` the
runs view at the URL `make ui` prints.
"""

from __future__ import annotations

import argparse
import base64
import fcntl
import importlib.util
import json
import os
import re
import select
import shutil
import signal
import subprocess
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from PIL import Image  # Pillow comes with matplotlib

SIZE = (1600, 1000)
GRACE_S = 5.0  # how long a process group may take to end on SIGTERM before SIGKILL
POLL_S = 3.0  # between the shots that tell whether a page has settled
# Chromium's flags for a quiet, self-contained headless run: no first-run, sync, update checks
QUIET = ["--headless", "--no-sandbox", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run",
         "--disable-dev-shm-usage", "--remote-debugging-pipe"]
# software WebGL (SwiftShader through ANGLE): the Rerun viewer draws nothing without WebGL
WEBGL = ["--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
VIEWER_URL = re.compile(r"connect at (http://\S+)")


def chromium() -> str:
    """The Chromium executable (Debian's `chromium` package, or Google's build)."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if found := shutil.which(name):
            return found
    raise FileNotFoundError("no Chromium found: apt-get install -y chromium")


@contextmanager
def _group(args: list[str], **kwargs) -> Iterator[subprocess.Popen]:
    """Run `args` in a new process group, killed as a whole when the block ends."""
    process = subprocess.Popen(args, start_new_session=True, **kwargs)
    try:
        yield process
    finally:
        # SIGTERM first, so a leader (Chromium, rerun's Python launcher) can reap its children
        for sig in (signal.SIGTERM, signal.SIGKILL):
            try:
                os.killpg(process.pid, sig)
            except ProcessLookupError:
                break  # the whole group has ended
            try:
                process.wait(timeout=GRACE_S)
                time.sleep(0.2)  # the leader gone, its children may still be ending
            except subprocess.TimeoutExpired:
                continue
        process.wait()


def _high_fd(fd: int) -> int:
    """A copy of `fd` numbered 10 or above (so moving pipes onto 3 and 4 clobbers neither)."""
    high = fcntl.fcntl(fd, fcntl.F_DUPFD, 10)
    os.close(fd)
    return high


class _DevTools:
    """Chromium's DevTools protocol over the pipe pair: commands in, results and events out."""

    def __init__(self, to_browser: int, from_browser: int, timeout_s: float) -> None:
        """Talk through the parent's ends of the two pipes, waiting at most `timeout_s`."""
        self.to_browser, self.from_browser, self.timeout_s = to_browser, from_browser, timeout_s
        self.buffer, self.next_id = b"", 0

    def call(self, method: str, params: dict | None = None, session: str | None = None) -> dict:
        """Send one command and return its result; raise on an error or a silent browser."""
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + self.timeout_s
        while True:
            while b"\0" not in self.buffer:
                left = deadline - time.monotonic()
                if left <= 0 or not select.select([self.from_browser], [], [], left)[0]:
                    raise TimeoutError(f"Chromium did not answer {method} in {self.timeout_s} s")
                chunk = os.read(self.from_browser, 1 << 20)
                if not chunk:
                    raise ConnectionError(f"Chromium closed its DevTools pipe during {method}")
                self.buffer += chunk
            raw, self.buffer = self.buffer.split(b"\0", 1)
            reply = json.loads(raw)
            if reply.get("id") != self.next_id:
                continue  # an event, or the answer to nothing we wait for
            if "error" in reply:
                raise RuntimeError(f"Chromium {method}: {reply['error']}")
            return reply["result"]


def screenshot(url: str, path: Path, wait_s: float, webgl: bool = False,
               size: tuple[int, int] = SIZE, settle_s: float = 0.0,
               scripts: tuple[str, ...] = ()) -> Path:
    """Save a PNG of `url` as headless Chromium shows it `wait_s` s after opening it.

    `scripts` are JavaScript run in the page one after another, each after `wait_s` more
    seconds (clicks that open a view, say). With `settle_s`, it then shoots every POLL_S
    seconds until two shots are the same (a page still loading data changes between them), for
    at most `settle_s` more seconds.
    """
    path = Path(path)
    to_read, to_write = (_high_fd(fd) for fd in os.pipe())
    from_read, from_write = (_high_fd(fd) for fd in os.pipe())

    def onto_3_and_4() -> None:
        """In the child: the pipe ends where --remote-debugging-pipe expects them."""
        os.dup2(to_read, 3)
        os.dup2(from_write, 4)

    with tempfile.TemporaryDirectory(prefix="screenshot-") as profile:
        args = [chromium(), *QUIET, *(WEBGL if webgl else []),
                f"--window-size={size[0]},{size[1]}", f"--user-data-dir={profile}"]
        try:
            # subprocess closes unlisted descriptors after preexec_fn: keep the 3 and 4 it made
            with _group(args, preexec_fn=onto_3_and_4, pass_fds=(3, 4),
                        stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                        stderr=subprocess.DEVNULL) as browser:
                os.close(to_read)
                os.close(from_write)
                to_read = from_write = -1
                devtools = _DevTools(to_write, from_read, timeout_s=60.0)
                target = devtools.call("Target.createTarget", {"url": "about:blank"})
                session = devtools.call("Target.attachToTarget", {
                    "targetId": target["targetId"], "flatten": True})["sessionId"]
                devtools.call("Emulation.setDeviceMetricsOverride", {
                    "width": size[0], "height": size[1], "deviceScaleFactor": 1,
                    "mobile": False}, session)
                devtools.call("Page.navigate", {"url": url}, session)
                time.sleep(wait_s)
                for script in scripts:
                    devtools.call("Runtime.evaluate", {"expression": script}, session)
                    time.sleep(wait_s)
                shot = _settled_shot(devtools, session, settle_s)
                _close(devtools, browser)
        finally:
            for fd in (to_read, to_write, from_read, from_write):
                if fd >= 0:
                    os.close(fd)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(shot)
    return path


def _settled_shot(devtools: _DevTools, session: str, settle_s: float) -> bytes:
    """A PNG of the page now, or once two shots POLL_S apart agree (within `settle_s`)."""
    deadline = time.monotonic() + settle_s
    shot = base64.b64decode(devtools.call("Page.captureScreenshot", {"format": "png"},
                                          session)["data"])
    while time.monotonic() < deadline:
        time.sleep(POLL_S)
        previous, shot = shot, base64.b64decode(devtools.call(
            "Page.captureScreenshot", {"format": "png"}, session)["data"])
        if shot == previous:
            break
    return shot


def _close(devtools: _DevTools, browser: subprocess.Popen) -> None:
    """Ask Chromium to quit, so it ends its helper processes itself, and wait for it."""
    try:
        devtools.call("Browser.close")
    except ConnectionError:
        pass  # it closed the pipe before answering: it is quitting
    try:
        browser.wait(timeout=GRACE_S)
    except subprocess.TimeoutExpired:
        pass  # the process group is killed when the block ends


@contextmanager
def served_recording(rrd: Path, start_timeout_s: float = 30.0) -> Iterator[str]:
    """Serve `rrd` in Rerun's web viewer on 127.0.0.1 and yield the URL that opens it."""
    # the rerun-sdk wheel's binary itself, not its Python launcher, which a signal would end
    # before it reaps the binary
    rerun = str(Path(importlib.util.find_spec("rerun_cli").origin).with_name("rerun"))
    # --serve-web, not --web-viewer: the latter also tries to open a desktop browser;
    # port 0 picks free ports, so a running viewer or MLflow UI is no obstacle
    args = [rerun, "--serve-web", "--bind", "127.0.0.1", "--port", "0",
            "--web-viewer-port", "0", str(rrd)]
    with tempfile.TemporaryFile("w+") as log, _group(args, stdout=log, stderr=log,
                                                      stdin=subprocess.DEVNULL) as viewer:
        deadline = time.monotonic() + start_timeout_s
        while not (found := VIEWER_URL.search(_read_all(log))):
            if viewer.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"the Rerun viewer did not start: {_read_all(log)[-500:]}")
            time.sleep(0.2)
        # the link names the data server "localhost", which may resolve to ::1 it is not bound to
        yield found.group(1).replace("localhost", "127.0.0.1")


def _read_all(file) -> str:
    """The whole text of an open log file so far."""
    file.seek(0)
    return file.read()


def rerun_viewer(rrd: Path, path: Path, wait_s: float = 15.0, settle_s: float = 90.0) -> Path:
    """Screenshot the Rerun web viewer showing the recording `rrd` into the PNG `path`."""
    with served_recording(Path(rrd)) as url:
        return screenshot(url, path, wait_s, webgl=True, settle_s=settle_s)


# The MLflow runs view as the docs show it, set up by clicks as a person would make them: the
# assistant panel closed; a few metric columns in, three attribute columns out; every job's
# nested trial runs expanded; the run-name column wide enough for the trial names.
_PICK = ("(names => names.map(n => {{ const e = Array.from(document.querySelectorAll('*')).find("
         "e => e.childElementCount == 0 && (e.innerText || '').trim() == n && e.closest("
         "'[data-radix-popper-content-wrapper]')); if (e) e.click(); return !!e; }}))({names})")
MLFLOW_RUNS_SCRIPTS = (
    "document.querySelector('button[aria-label=Close]')?.click();"
    "document.querySelector('button[data-testid=column-selection-dropdown]').click();",
    _PICK.format(names=json.dumps(["Dataset", "Source", "Models", "max_height", "cost",
                                   "trials_to_success", "success"])),
    "document.dispatchEvent(new KeyboardEvent('keydown', {key: 'Escape', bubbles: true}));"
    "document.body.click();"
    "document.querySelectorAll('button[data-component-id*=runnamecellrenderer]')"
    ".forEach(b => b.click());",
    "(() => { const cell = Array.from(document.querySelectorAll('.ag-header-cell')).find("
    "c => (c.innerText || '').trim() == 'Run Name');"
    "const handle = cell.querySelector('.ag-header-cell-resize');"
    "const box = handle.getBoundingClientRect();"
    "const at = {bubbles: true, clientX: box.left + box.width / 2,"
    " clientY: box.top + box.height / 2, button: 0, buttons: 1};"
    "handle.dispatchEvent(new MouseEvent('mousedown', at));"
    "for (let i = 1; i <= 10; i++) document.dispatchEvent("
    "new MouseEvent('mousemove', {...at, clientX: at.clientX + 16 * i}));"
    "document.dispatchEvent(new MouseEvent('mouseup', {...at, clientX: at.clientX + 160})); })()",
)


def mlflow_runs_view(url: str, path: Path, wait_s: float = 8.0) -> Path:
    """Screenshot the MLflow UI's runs view at `url` with its trials expanded and metric
    columns shown (MLFLOW_RUNS_SCRIPTS) into the PNG `path`."""
    return screenshot(url, path, wait_s, scripts=MLFLOW_RUNS_SCRIPTS, settle_s=30.0)


def shrink(path: Path, colors: int = 256) -> Path:
    """Rewrite the PNG `path` with a palette of `colors` (a UI shot keeps its look, ~1/3 size)."""
    with Image.open(path) as image:
        small = image.convert("RGB").quantize(colors=colors, method=Image.Quantize.MEDIANCUT)
    small.save(path, optimize=True)
    return Path(path)


def main() -> None:
    """Command line: screenshot an .rrd in the Rerun viewer, or an MLflow UI's runs view."""
    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("source", help="an .rrd file, or the URL `make ui` prints")
    parser.add_argument("png", type=Path)
    parser.add_argument("--wait", type=float, default=15.0, help="seconds before the first shot")
    parser.add_argument("--settle", type=float, default=90.0,
                        help="at most this many more seconds for the viewer to stop changing")
    parser.add_argument("--colors", type=int, default=0,
                        help="shrink the PNG to a palette of this many colours (0: keep)")
    args = parser.parse_args()
    if args.source.startswith(("http://", "https://")):
        path = mlflow_runs_view(args.source, args.png, min(args.wait, 8.0))
    else:
        path = rerun_viewer(Path(args.source), args.png, args.wait, args.settle)
    print(shrink(path, args.colors) if args.colors else path)


if __name__ == "__main__":
    main()
