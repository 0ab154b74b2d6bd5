"""The import time of each DVC stage's entry point and of the app."""

from __future__ import annotations

import statistics
import subprocess
import sys

from pipeline.project import PROJECT_ROOT
from pipeline.steps.sequence import STEPS


def entry_points() -> dict[str, str]:
    """What each DVC stage's process imports before its work (`python -m pipeline.dvc_stages
    STAGE` loads its steps' modules), and the app's `python -m pipeline.run`."""
    steps = {name: f"import pipeline.dvc_stages, {step.module}" for name, step in STEPS.items()}
    return {**steps, "report": "import pipeline.dvc_report", "run": "import pipeline.run"}


def bench_imports(repeats: int) -> dict:
    """Import time of every DVC stage's entry point in a fresh interpreter (median), the worst."""
    result = {}
    for name, statement in entry_points().items():
        code = f"import time; t = time.perf_counter(); {statement}; print(time.perf_counter() - t)"
        times = [float(subprocess.run([sys.executable, "-c", code], cwd=PROJECT_ROOT,
                                      capture_output=True, text=True, check=True).stdout)
                 for _ in range(repeats)]
        result[f"import_{name}_s"] = statistics.median(times)
    result["import_max_s"] = max(result.values())
    return result
