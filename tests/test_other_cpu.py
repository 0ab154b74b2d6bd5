"""The stand-in for another CPU (`tests/other_cpu.py`, run by `make test`) takes effect."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from pipeline.machine import simd_group

LAUNCHER = Path(__file__).with_name("other_cpu.py")
PROBE = "import json; from pipeline.machine import machine; print(json.dumps(machine()))"


def _probe(command: list[str]) -> dict:
    """The machine's facts (`pipeline.machine`) as a fresh interpreter sees them."""
    done = subprocess.run(command + [sys.executable, "-c", PROBE], capture_output=True,
                          text=True, check=True, timeout=120)
    return json.loads(done.stdout.splitlines()[-1])


def test_the_newest_dispatch_group_and_the_blas_kernel_change():
    """Under the launcher numpy no longer dispatches to this machine's newest group, and
    OpenBLAS runs another kernel, so the suite's second pass really computes differently."""
    if simd_group() not in ("X86_V4", "X86_V3"):
        pytest.skip("this CPU has no AVX2: numpy dispatches to nothing newer to take away")
    native = _probe([])
    other = _probe([sys.executable, str(LAUNCHER)])
    assert native["simd"] == simd_group() and other["simd"] != native["simd"]
    if "OPENBLAS_CORETYPE" not in os.environ:  # a machine that sets it keeps its own kernel
        assert set(other["blas"]).isdisjoint(native["blas"])
