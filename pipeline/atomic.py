"""Files that appear complete or not at all: written beside their place, then renamed.

Standard library only (and `pipeline.errors`' signal handling), so that a DVC stage skipping a
trial writes its files this way too without loading a library.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from pipeline.errors import signals_deferred


def _umask() -> int:
    """The process's file-creation mask (reading it means setting it: set back at once)."""
    umask = os.umask(0)
    os.umask(umask)
    return umask


@contextlib.contextmanager
def atomic_output(path: Path) -> Iterator[Path]:
    """Yield a temporary path beside `path`; on success rename it over `path`, else remove it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        # mkstemp makes the file private (0600); give it the permissions of an ordinary file.
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


@contextlib.contextmanager
def replaced_folder(folder: Path, whole: bool = True) -> Iterator[Path]:
    """Yield a staging folder beside `folder`; on success its contents replace `folder`'s:
    the whole folder, or with `whole=False` item by item, other items of `folder` kept.

    Moving into place and removing the staging folder hold SIGINT and SIGTERM back, so a second
    Ctrl-C cannot leave a half-moved folder or a stray staging folder.
    """
    folder = Path(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(dir=folder.parent, prefix=f".{folder.name}.staging."))
    # mkdtemp makes the folder private (0700); the folder it becomes is an ordinary one.
    os.chmod(staging, 0o777 & ~_umask())
    try:
        yield staging
        with signals_deferred():
            if whole:
                if folder.exists():
                    shutil.rmtree(folder)
                staging.replace(folder)
            else:
                folder.mkdir(parents=True, exist_ok=True)
                for item in staging.iterdir():
                    target = folder / item.name
                    if target.is_dir():
                        shutil.rmtree(target)
                    item.replace(target)
    finally:
        with signals_deferred():
            shutil.rmtree(staging, ignore_errors=True)


def atomic_write(path: Path, write) -> None:
    """Write a file through `write(handle)` so that it appears complete or not at all."""
    with atomic_output(path) as tmp, open(tmp, "wb") as handle:
        write(handle)


def write_bytes(path: Path, data: bytes) -> None:
    """Atomically write a file."""
    atomic_write(path, lambda f: f.write(data))


def write_text(path: Path, text: str) -> None:
    """Atomically write a text file."""
    write_bytes(path, text.encode())
