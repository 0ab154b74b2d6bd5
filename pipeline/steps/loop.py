"""The whole job in one process: the steps of `pipeline.steps.sequence` in their order, trial
after trial until one succeeds or `trials.max` is reached."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from pipeline import io
from pipeline.config import Config
from pipeline.pause import pause_point
from pipeline.steps import layout
from pipeline.steps.demonstrate import demonstrate
from pipeline.steps.evaluate import evaluate
from pipeline.steps.execute import execute
from pipeline.steps.fit import fit
from pipeline.steps.ingest import ingest
from pipeline.steps.plan import plan
from pipeline.steps.sequence import (
    DEMONSTRATE,
    EVALUATE,
    EXECUTE,
    FIT,
    INGEST,
    JOB_STEPS,
    PLAN,
    TRIAL_STEPS,
    Step,
)
from pipeline.steps.skip import learner_succeeded
from pipeline.steps.summary import summarize

# Each step's function, the one of its name in its module (`pipeline.steps.sequence`).
WORK: dict[Step, Callable[..., object]] = {
    DEMONSTRATE: demonstrate, INGEST: ingest, FIT: fit, PLAN: plan, EXECUTE: execute,
    EVALUATE: evaluate,
}


def run_step(step: Step, config: Config, job: Path, *trial: int) -> float:
    """Run a step on a job directory (a trial step takes the trial number); the seconds its
    work took, its module's imports not counted."""
    begin = time.perf_counter()
    WORK[step](config, Path(job), *trial)
    return time.perf_counter() - begin


def run_trials(config: Config, job: Path, between: Callable[[], None] | None = None) -> dict:
    """The whole job in-process: the demonstration, then trials until success or trials.max.

    `between` is called after each step (the tracking worker's verdict may stop the job).
    `timings.json` gets each step's seconds summed over the trials, imports not counted;
    `compute_s`, the learning's: the trial steps' sum; and the wall-clock (Unix) times the job
    started and each trial began and ended, which its MLflow runs show.
    """
    job = Path(job)
    between = between or (lambda: None)
    seconds: dict[str, float] = {}
    started = time.time()
    trials_wall: dict[str, list[float]] = {}
    for step in JOB_STEPS:
        seconds[step.name] = run_step(step, config, job)
        between()
    for k in range(1, config.trials.max + 1):
        begin = time.time()
        for step in TRIAL_STEPS:
            seconds[step.name] = seconds.get(step.name, 0.0) + run_step(step, config, job, k)
            between()
        trials_wall[str(k)] = [begin, time.time()]
        # A test may hold the job here, trial k's outputs staged (pipeline.pause); else a no-op.
        pause_point("trial_done")
        if learner_succeeded(job, k):
            break
    compute = sum(seconds[step.name] for step in TRIAL_STEPS)
    io.write_json(job / layout.TIMINGS, {"steps_s": seconds, "compute_s": compute,
                                         "started": started, "trials_wall": trials_wall})
    return summarize(config, job, config.trials.max)
