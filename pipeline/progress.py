"""Progress on long work: a bar on a terminal (stderr), nothing when it is a file or a pipe."""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator
from typing import IO, TypeVar

from tqdm import tqdm

T = TypeVar("T")


def progress(items: Iterable[T], description: str, total: int | None = None,
             stream: IO[str] | None = None) -> Iterator[T]:
    """`items`, drawing a bar of how many have come as they come (tqdm's `disable=None`
    turns it off where `stream`, default stderr, is not a terminal, as in CI and logs)."""
    yield from tqdm(items, desc=description, total=total, file=stream or sys.stderr,
                    disable=None, dynamic_ncols=True, leave=False, unit="")
