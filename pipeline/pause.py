"""A test-only hook: hold the job at a named point until a signal stops it.

With `SWINGUP_PAUSE_AT="<point>:<marker file>"` in the environment, the first call of
`pause_point("<point>")` writes the marker file (the job's pid) and then waits for a signal, so
a test can send SIGINT or SIGTERM while the job is provably at that point. Without the variable
(every normal run) `pause_point` is one environment lookup.
"""

from __future__ import annotations

import os
import threading
import time
from pathlib import Path

PAUSE_ENV = "SWINGUP_PAUSE_AT"
WAKE_S = 0.1  # how soon a signal handled by another thread is acted on while paused


def pause_point(name: str) -> None:
    """At the point `SWINGUP_PAUSE_AT` names, write its marker file and wait for a signal.

    The spec is `<point>:<marker file>` (the file's path may itself contain ':'). The first
    time the named point is reached this never returns: it writes the marker atomically
    (written beside it, then renamed, so a reader never sees it half-written) holding the pid,
    then sleeps until a signal handler raises, as `pipeline.errors.interruptible` does for
    SIGINT and SIGTERM, so later occurrences of the point are never reached. Another point,
    an unset variable or a thread other than the main one (which never runs signal handlers)
    returns at once. The point must not be inside `signals_deferred`, whose handlers do not
    raise.
    """
    spec = os.environ.get(PAUSE_ENV)
    if not spec:
        return
    point, _, marker = spec.partition(":")
    if point != name or not marker or threading.current_thread() is not threading.main_thread():
        return
    target = Path(marker)
    partial = target.with_name(f".{target.name}.{os.getpid()}.partial")
    partial.write_text(f"{os.getpid()}\n")
    partial.replace(target)
    while True:
        # A sleep rather than signal.pause(): a signal the kernel hands to another thread only
        # flags Python's handler, which the main thread then runs when its sleep ends.
        time.sleep(WAKE_S)
