"""The machine a measurement ran on: CPU model, cores, numpy's SIMD group, OpenBLAS's kernel.

Generated numbers (bench.json, robustness.json) carry it, since absolute speeds differ between
machines and floating-point results can differ in their last bits.
"""

from __future__ import annotations

import os
import platform
from pathlib import Path

from numpy._core._multiarray_umath import __cpu_features__
from threadpoolctl import threadpool_info

CPUINFO = Path("/proc/cpuinfo")
SIMD_GROUPS = ("X86_V4", "X86_V3", "X86_V2", "ASIMD")  # numpy's dispatch groups, newest first


def cpu_model() -> str:
    """The CPU's model name as the kernel reports it (the architecture where it does not)."""
    try:
        for line in CPUINFO.read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def simd_group() -> str:
    """The newest SIMD feature group numpy dispatches to here (NPY_DISABLE_CPU_FEATURES counts)."""
    return next((group for group in SIMD_GROUPS if __cpu_features__.get(group)), "baseline")


def blas_kernels() -> list[str]:
    """The OpenBLAS kernels numpy's and scipy's BLAS run (OPENBLAS_CORETYPE counts)."""
    return sorted({str(info.get("architecture")) for info in threadpool_info()
                   if info.get("internal_api") == "openblas"})


def machine() -> dict:
    """The machine's facts as plain data, for a JSON file."""
    return {"cpu": cpu_model(), "cores": os.cpu_count(), "simd": simd_group(),
            "blas": blas_kernels(), "python": platform.python_version()}


def describe(facts: dict) -> str:
    """One line naming a machine, e.g. `AMD EPYC, 2 cores, numpy X86_V3, OpenBLAS Haswell`."""
    return (f"{facts['cpu']}, {facts['cores']} cores, numpy {facts['simd']}, "
            f"OpenBLAS {'/'.join(facts['blas']) or 'not loaded'}")


def run_line(results: dict) -> str:
    """The sentence a study's report names its run by: date, commit, machine, wall time and
    worker processes (the keys of the study's results)."""
    return (f"Run {results['date']} at commit {results['commit'] or 'unknown'} on "
            f"{describe(results['machine'])}: {results['wall_time_s']:.0f} s wall time on "
            f"{results['workers']} worker processes.")
