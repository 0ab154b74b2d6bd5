"""A content-addressed cache of the synthetic demonstrator's noise-free motions, in outputs/.

A designed swing-up integrates up to 56 candidate pumping accelerations, and balancing data
integrate 15 pieces of ODE: seconds of work for motions that are functions of their arguments
alone. Each is computed once per distinct arguments and code: the key hashes the arguments,
the source of the demonstrator's modules and the numerical libraries' versions. The seed's
measurement noise is added after, so a job's files are the same bytes with or without the
cache. The key also names the CPU and the numerics it was computed with (numpy's SIMD group,
OpenBLAS's kernel), which move the last bits: a run as on another CPU computes its own entries.
Entries are written to a temporary file and renamed, so parallel jobs never read half
of one; an unreadable entry is computed again.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from importlib.metadata import version
from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.machine import cpu_model, simd_group
from pipeline.project import PROJECT_ROOT
from stages.errors import InputError
from stages.ingest.demonstrator import Recording

CACHE = PROJECT_ROOT / "outputs" / "cache" / "demonstrator"
# The demonstrator and the modules it takes values from: a change to any changes every key.
SOURCES = ("stages/ingest/demonstrator.py", "stages/task.py", "stages/vocabulary.py")
LIBRARIES = ("numpy", "scipy", "control")


def motion_key(kind: str, **inputs: object) -> str:
    """The cache key of a motion of `kind` computed from `inputs` (scalars, tuples, arrays)."""
    digest = hashlib.sha256(kind.encode() + b"\0")
    numerics = (cpu_model(), simd_group(), os.environ.get("OPENBLAS_CORETYPE", ""))
    digest.update(json.dumps(numerics).encode() + b"\0")
    for library in LIBRARIES:
        digest.update(f"{library}={version(library)}\0".encode())
    for source in SOURCES:
        digest.update((PROJECT_ROOT / source).read_bytes() + b"\0")
    for name in sorted(inputs):
        value = inputs[name]
        digest.update(name.encode() + b"=")
        if isinstance(value, np.ndarray):
            digest.update(f"{value.dtype.str}{value.shape}".encode() + value.tobytes())
        else:
            digest.update(json.dumps(value).encode())
        digest.update(b"\0")
    return digest.hexdigest()


def cached_motion(key: str, compute: Callable[[], Recording],
                  cache: Path | None = None) -> Recording:
    """The motion stored under `key` (in `cache`, default `CACHE`), or `compute()`'s, stored
    there for the next job."""
    path = Path(cache or CACHE) / f"{key}.npz"
    if path.is_file():
        try:
            arrays = io.read_npz(path)
            return Recording(t=arrays["t"], theta=arrays["theta"], x=arrays["x"])
        except InputError:
            pass  # a damaged entry (a disk filled mid-write elsewhere) is recomputed
    motion = compute()
    io.write_npz(path, t=motion.t, theta=motion.theta, x=motion.x)
    return motion
