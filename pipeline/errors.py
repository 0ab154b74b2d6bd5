"""One-line errors for bad input (exit status 2) and for interruptions, no traceback.

SIGINT and SIGTERM inside `interruptible()` raise `Interrupted`, so `finally` blocks remove
staged outputs and MLflow `with` blocks end their runs as KILLED instead of leaving them
RUNNING (SIGTERM's default action would kill the process with no clean-up at all).
"""

from __future__ import annotations

import contextlib
import functools
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from types import FrameType
from typing import TypeVar

from stages.errors import InputError

T = TypeVar("T")

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def exit_on_input_error(main: Callable[..., T]) -> Callable[..., T]:
    """Run `main`; on InputError print `error: <message>` to stderr and exit with status 2."""

    @functools.wraps(main)
    def wrapper(*args, **kwargs):
        try:
            return main(*args, **kwargs)
        except InputError as error:
            print(f"error: {error}", file=sys.stderr)
            raise SystemExit(2) from None

    return wrapper


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived inside `interruptible()`; `context` says what was stopped."""

    def __init__(self, signum: int, context: str = "") -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum
        self.context = context


def _raise_interrupted(signum: int, frame: FrameType | None) -> None:
    """Signal handler: turn SIGINT or SIGTERM into an Interrupted exception."""
    raise Interrupted(signum)


@contextlib.contextmanager
def interruptible() -> Iterator[None]:
    """Inside the block SIGINT and SIGTERM raise Interrupted (main thread only; elsewhere as is)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, _raise_interrupted) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


@contextlib.contextmanager
def signals_deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back until the block ends, then act on them (a short step)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    previous = {s: signal.signal(s, lambda signum, frame: caught.append(signum))
                for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        if caught:
            signal.raise_signal(caught[0])


def exit_on_interrupt(main: Callable[..., T]) -> Callable[..., T]:
    """Run `main`; on Interrupted print one line to stderr and exit with 128 + signal number."""

    @functools.wraps(main)
    def wrapper(*args, **kwargs):
        try:
            return main(*args, **kwargs)
        except Interrupted as stop:
            name = signal.Signals(stop.signum).name
            print(f"interrupted by {name}" + (f": {stop.context}" if stop.context else ""),
                  file=sys.stderr)
            raise SystemExit(128 + stop.signum) from None

    return wrapper
