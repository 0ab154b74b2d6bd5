"""The project on disk: its root, its git commit and a digest of its code."""

from __future__ import annotations

import functools
import hashlib
import subprocess
from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parent.parent
CODE_FOLDERS = ("pipeline", "stages")  # what `code_digest` hashes


def user_path(path: str) -> Path:
    """A user path, relative to the project root when not absolute."""
    p = Path(path)
    return p if p.is_absolute() else PROJECT_ROOT / p


def project_commit() -> str | None:
    """The project's git commit (short hash), None outside a repository."""
    try:
        done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=PROJECT_ROOT,
                              capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() or None


@functools.cache
def code_digest() -> str:
    """A short hash of the project's code (the .py files of pipeline/ and stages/).

    A finished run is reused only for the same config *and* this digest: after a change to the
    code, the same config is a different experiment.
    """
    digest = hashlib.sha256()
    for path in sorted(p for folder in CODE_FOLDERS
                       for p in (PROJECT_ROOT / folder).rglob("*.py")):
        digest.update(path.relative_to(PROJECT_ROOT).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]
