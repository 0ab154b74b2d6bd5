"""Files that appear complete or not at all: written beside their place, then renamed.

A folder is built in a hidden staging folder beside it (`.NAME.staging.XXXX`), which its process
holds locked (`flock`) while it lives; one that a `kill -9` left behind is unlocked, and the next
folder staged beside it removes it. Standard library only (and `pipeline.errors`' signal
handling), so that a DVC stage skipping a trial writes its files this way too without loading a
library.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from pipeline.errors import signals_deferred

STAGING = ".staging."  # in the name of every staging folder: `.NAME.staging.XXXX`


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
    remove_stale_staging(folder.parent)
    staging, lock = _locked_staging(folder)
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
            os.close(lock)


def _same_folder(path: Path, fd: int) -> bool:
    """Whether `path` still names the folder open as `fd` (not removed since it was opened)."""
    try:
        return os.stat(path).st_ino == os.fstat(fd).st_ino
    except OSError:
        return False


def _locked_staging(folder: Path) -> tuple[Path, int]:
    """A new staging folder beside `folder` and its open descriptor, holding its lock.

    A run removing stale folders may take the new folder before it is locked; then another is
    made. Where the file system has no `flock` the folder is unlocked, and never removed as stale.
    """
    while True:
        staging = Path(tempfile.mkdtemp(dir=folder.parent, prefix=f".{folder.name}{STAGING}"))
        try:
            fd = os.open(staging, os.O_RDONLY)
        except FileNotFoundError:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
        except OSError:
            return staging, fd
        if _same_folder(staging, fd):
            return staging, fd
        os.close(fd)


def remove_stale_staging(parent: Path) -> list[Path]:
    """Remove the staging folders in `parent` that no live process holds (a `kill -9` left
    them); return them. One whose lock cannot be tested is kept."""
    removed = []
    for path in sorted(Path(parent).glob(f".*{STAGING}*")):
        try:
            fd = os.open(path, os.O_RDONLY | os.O_DIRECTORY)
        except OSError:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:  # held by a live process, or no flock here
            os.close(fd)
            continue
        try:
            if _same_folder(path, fd):
                shutil.rmtree(path, ignore_errors=True)
                removed.append(path)
        finally:
            os.close(fd)
    return removed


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
