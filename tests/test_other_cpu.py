"""The stand-in for another CPU (`tests/other_cpu.py`, run by `make test`) takes effect."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from numpy._core._multiarray_umath import __cpu_features__

LAUNCHER = Path(__file__).with_name("other_cpu.py")
PROBE = """
import json, threadpoolctl
from numpy._core._multiarray_umath import __cpu_features__ as features
kernels = [i.get("architecture") for i in threadpoolctl.threadpool_info()]
print(json.dumps({"features": features, "kernels": kernels}))
"""


def _probe(command: list[str]) -> dict:
    """numpy's enabled CPU features and OpenBLAS's kernels in a fresh interpreter."""
    done = subprocess.run(command + [sys.executable, "-c", PROBE], capture_output=True,
                          text=True, check=True, timeout=120)
    return json.loads(done.stdout.splitlines()[-1])


def test_the_newest_dispatch_group_and_the_blas_kernel_change():
    """Under the launcher numpy no longer dispatches to this machine's newest group, and
    OpenBLAS runs another kernel, so the suite's second pass really computes differently."""
    newest = next((group for group in ("X86_V4", "X86_V3") if __cpu_features__.get(group)), None)
    if newest is None:
        pytest.skip("this CPU has no AVX2: numpy dispatches to nothing newer to take away")
    native = _probe([])
    other = _probe([sys.executable, str(LAUNCHER)])
    assert native["features"][newest] and not other["features"][newest]
    if "OPENBLAS_CORETYPE" not in os.environ:  # a machine that sets it keeps its own kernel
        assert set(other["kernels"]).isdisjoint(native["kernels"])
