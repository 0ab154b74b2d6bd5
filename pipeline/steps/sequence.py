"""The order of the steps, defined once: the in-process trial loop and dvc.yaml follow it.

A job is `demonstrate`, `ingest`, then per trial `fit -> plan -> execute -> evaluate` until a
trial succeeds or `trials.max` is reached (§6). Each step is the function of its own name in
its own module (`pipeline.steps.<name>`), imported when it runs, so a DVC stage process imports
its step's code only. The files a step reads and writes and the params it depends on are
declared here too: `pipeline.dvcfile` writes dvc.yaml from them.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from pipeline import io
from pipeline.config import Config
from pipeline.pause import pause_point
from pipeline.steps.layout import learner_before, trial_dir
from pipeline.steps.summary import summarize

PREVIOUS, THIS = "{prev}", "{k}"  # trial placeholders in the declared paths
TIMINGS = "timings.json"  # an in-process job's step times (the bench reads them)


@dataclass(frozen=True)
class Step:
    """One step: its name (and module's), the job files it reads and writes, its params.

    Paths are relative to the job directory; in a trial step `{k}` is this trial, `{prev}` the
    one before. `carries` are the written files that hold the learner's state: a trial that
    does not run takes them from the trial before.
    """

    name: str
    reads: tuple[str, ...]
    writes: tuple[str, ...]
    params: tuple[str, ...]
    carries: tuple[str, ...] = ()

    @property
    def module(self) -> str:
        """The module holding the step's function."""
        return f"pipeline.steps.{self.name}"

    def run(self, config: Config, job: Path, *trial: int) -> float:
        """Run the step on a job directory (trial steps take the trial number); the seconds
        its work took, its module's imports not counted."""
        work = getattr(importlib.import_module(self.module), self.name)
        begin = time.perf_counter()
        work(config, Path(job), *trial)
        return time.perf_counter() - begin


DEMONSTRATE = Step(
    "demonstrate", reads=(), writes=("demo",),
    params=("seed", "capture", "demo.path", "demo.balance_path", "demo.demonstrator",
            "demo.video", "smoothing.swing", "demo.length_m", "demo.rescale",
            "demo.rescale_to_m",  # a swing-up is checked as ingestion will see it (a video's;
            # pumps=auto: the designed one that fits the robot's hand)
            "feasibility",
            "robot"),  # the designed swing-up ends inside `capture`; `robot`: §5's pendulum
)
INGEST = Step(
    "ingest", reads=("demo",), writes=("ingest", "trials/0"),
    params=("capture.angle_rad", "capture.velocity_rad_s", "smoothing.swing",
            "smoothing.balance", "model.hand_from", "demo.length_m", "demo.rescale",
            "demo.rescale_to_m", "demo.demonstrator.length_m",
            "robot",  # a demonstration is rescaled to the robot's pendulum
            "feasibility", "demo.path", "demo.demonstrator.pumps"),  # the warning's line
)
TRIAL_STEPS = (
    Step("fit",
         reads=("ingest/balancing.npz", "trials/{prev}/database.npz",
                "trials/{prev}/learner.json"),
         writes=("trials/{k}/model.json",),
         params=("model.kind", "model.angle_at", "model.window_frames", "model.hand_from",
                 "model.lwr", "balance", "robot", "trials.max",
                 # the estimator's losses are fitted to the trials smoothed as the model's are
                 "model.trial_smoother", "model.trial_smoothing", "model.trial_jerk_psd")),
    Step("plan",
         reads=("ingest/demonstration.npz", "trials/{prev}/learner.json",
                "trials/{prev}/database.npz", "trials/{k}/model.json"),
         writes=("trials/{k}/plan.npz",),
         params=("planner", "robot", "capture", "trials.max")),  # robot: the hand's limits
    Step("execute",
         reads=("trials/{prev}/learner.json", "trials/{k}/plan.npz", "trials/{k}/model.json"),
         writes=("trials/{k}/record.npz",),
         params=("seed", "robot", "capture", "success.hold_s", "trials.max")),
    Step("evaluate",
         reads=("ingest/demonstration.npz", "trials/{prev}/learner.json",
                "trials/{prev}/database.npz", "trials/{k}/record.npz", "trials/{k}/plan.npz",
                "trials/{k}/model.json"),
         writes=("trials/{k}/evaluation.json", "trials/{k}/learner.json",
                 "trials/{k}/database.npz"),
         params=("adjust", "success", "capture", "planner", "robot", "model", "trials.max"),
         carries=("trials/{k}/learner.json", "trials/{k}/database.npz")),
)
STEPS = {step.name: step for step in (DEMONSTRATE, INGEST, *TRIAL_STEPS)}


def trial_needed(config: Config, job: Path, k: int) -> bool:
    """Trial k runs unless an earlier trial succeeded or k is beyond trials.max."""
    return k <= config.trials.max and not learner_before(job, k).succeeded


def run_trial_step(config: Config, job: Path, step: Step, k: int) -> None:
    """Run a trial step, or for a trial that does not run, stand in for its outputs.

    A stage DVC unrolls must write every declared output: the learner's state (`carries`) is
    taken from trial k-1, any other output marks the trial skipped.
    """
    if trial_needed(config, job, k):
        step.run(config, job, k)
        return
    for path in step.writes:
        out = Path(job) / path.replace(THIS, str(k))
        if path in step.carries:
            io.write_bytes(out, (trial_dir(job, k - 1) / out.name).read_bytes())
        elif out.suffix == ".npz":
            io.write_npz(out, skipped=True)
        else:
            io.write_json(out, {"skipped": True})


def run_trial(config: Config, job: Path, k: int) -> None:
    """Trial k's steps in order (`run_trial_step` each): DVC's stage of one trial."""
    for step in TRIAL_STEPS:
        run_trial_step(config, job, step, k)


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
    for step in (DEMONSTRATE, INGEST):
        seconds[step.name] = step.run(config, job)
        between()
    for k in range(1, config.trials.max + 1):
        begin = time.time()
        for step in TRIAL_STEPS:
            seconds[step.name] = seconds.get(step.name, 0.0) + step.run(config, job, k)
            between()
        trials_wall[str(k)] = [begin, time.time()]
        # A test may hold the job here, trial k's outputs staged (pipeline.pause); else a no-op.
        pause_point("trial_done")
        if learner_before(job, k + 1).succeeded:
            break
    compute = sum(seconds[step.name] for step in TRIAL_STEPS)
    io.write_json(job / TIMINGS, {"steps_s": seconds, "compute_s": compute,
                                  "started": started, "trials_wall": trials_wall})
    return summarize(config, job, config.trials.max)

