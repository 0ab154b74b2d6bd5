"""Whole jobs and a sweep, each in its own process as a user runs them."""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pipeline import io
from pipeline.project import PROJECT_ROOT
from pipeline.steps import layout

SWEEP = ["model=parametric,nonparametric", "demo=one_pump,two_pump", "adjust=delta_theta,c"]



def run_command(command: list[str], env: dict[str, str], cwd: Path = PROJECT_ROOT
                ) -> tuple[float, int, float]:
    """Run a command: (wall s, exit status, peak resident memory of the process in MB)."""
    # stderr goes to a file, not a pipe: a pipe nobody reads while waiting fills and hangs both.
    with tempfile.TemporaryFile() as stderr:
        begin = time.perf_counter()
        process = subprocess.Popen(command, cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                                   stderr=stderr)
        _, status, usage = os.wait4(process.pid, 0)
        seconds = time.perf_counter() - begin
        process.returncode = os.waitstatus_to_exitcode(status)
        if process.returncode != 0:
            stderr.seek(0)
            error = stderr.read().decode(errors="replace").strip().splitlines()
            raise RuntimeError(f"{' '.join(command)} failed ({process.returncode}): "
                               f"{error[-1] if error else ''}")
    return seconds, process.returncode, usage.ru_maxrss / 1024.0


def user_env() -> dict[str, str]:
    """The environment a user's shell gives a job: the venv's commands first on PATH."""
    return {**os.environ, "MPLBACKEND": "Agg", "DVC_NO_ANALYTICS": "1",
            "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}


def bench_jobs(work: Path, repeats: int, quick: bool) -> dict:
    """The default job with tracking off and on, alternately, and the 8-job sweep (2 workers).

    The tracking-off job's own `timings.json` gives its learning compute (fit, plan, execute,
    evaluate, imports not counted): the overhead ratio is the job's wall time over that.
    """
    env = user_env()
    store = [f"tracking.uri=sqlite:///{work / 'mlflow.db'}", "tracking.skip_finished=false"]
    app = [sys.executable, "-m", "pipeline.run"]
    kinds = {"off": ["tracking=off"], "on": store}
    walls: dict[str, list[float]] = {"off": [], "on": []}
    peaks, compute = [], []
    warmup = 0 if quick else 1  # a round that creates the store and the demonstrator's cache
    for i in range(warmup + repeats):
        for kind, overrides in kinds.items():
            folder = work / f"job-{kind}" / str(i)
            wall, _, peak = run_command([*app, f"hydra.run.dir={folder}", *overrides], env)
            if i < warmup:
                continue
            walls[kind].append(wall)
            peaks.append(peak)
            if kind == "off":
                compute.append(io.read_json(folder / layout.TIMINGS)["compute_s"])
    job_s, untracked_s = statistics.median(walls["on"]), statistics.median(walls["off"])
    compute_s = statistics.median(compute)
    result = {"default_job_s": job_s, "default_job_untracked_s": untracked_s,
              "default_job_compute_s": compute_s,
              "default_job_overhead_ratio": untracked_s / compute_s,
              "tracking_cost_ratio": job_s / untracked_s, "default_job_peak_mb": max(peaks)}
    if quick:
        return result
    sweep_s, _, _ = run_command([*app, "-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2",
                          *SWEEP, f"hydra.sweep.dir={work / 'sweep'}", *store], env)
    return {**result, "sweep8_s": sweep_s, "sweep8_vs_jobs_ratio": sweep_s / (8 * job_s / 2)}
