"""Run a command as on another CPU: `python tests/other_cpu.py COMMAND...` (docs/testing.md).

numpy's SIMD dispatch is limited below the newest feature group this machine has
(`NPY_DISABLE_CPU_FEATURES`), and OpenBLAS, which ignores numpy's knob, runs another kernel
(`OPENBLAS_CORETYPE`). Transcendental functions and BLAS reductions then differ in their last
bits, as they do between machines; MuJoCo and scipy's compiled code are unchanged, so this is a
stand-in for a second machine, not a proof.
"""

from __future__ import annotations

import os
import sys

from pipeline.machine import blas_kernels, simd_group

# What to disable where a dispatch group is the newest this machine has (older: nothing).
DISABLED = {"X86_V4": "X86_V4 AVX512_ICL AVX512_SPR", "X86_V3": "X86_V3"}
# An OpenBLAS kernel every x86-64 CPU with AVX runs; on such a CPU itself, the one before it.
OTHER_KERNEL, OLDER_KERNEL = "Sandybridge", "Nehalem"


def disabled_features() -> str:
    """The value of NPY_DISABLE_CPU_FEATURES that takes away this machine's newest group."""
    return DISABLED.get(simd_group(), "")


def other_kernel() -> str:
    """An OpenBLAS kernel other than the one this machine's OpenBLAS picks by itself."""
    return OLDER_KERNEL if OTHER_KERNEL in blas_kernels() else OTHER_KERNEL


def other_cpu_environment() -> dict[str, str]:
    """The variables to set; a machine that sets OPENBLAS_CORETYPE itself keeps its own."""
    variables = {"NPY_DISABLE_CPU_FEATURES": disabled_features()}
    if "OPENBLAS_CORETYPE" not in os.environ:
        variables["OPENBLAS_CORETYPE"] = other_kernel()
    return {name: value for name, value in variables.items() if value}


def main(argv: list[str]) -> None:
    """Print the emulated CPU's settings in one line, then replace this process by the command."""
    if not argv:
        raise SystemExit("usage: python tests/other_cpu.py COMMAND [ARG...]")
    variables = other_cpu_environment()
    settings = " ".join(f"{name}={value!r}" for name, value in variables.items())
    print(f"as on another CPU: {settings or 'nothing to limit on this machine'}", flush=True)
    os.execvpe(argv[0], argv, {**os.environ, **variables})


if __name__ == "__main__":
    main(sys.argv[1:])
