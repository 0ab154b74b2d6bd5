"""One-line errors for bad input: exit status 2, no traceback."""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from typing import TypeVar

from pipeline.vocabulary import InputError

T = TypeVar("T")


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
