"""The steps of a job in their order, declared once: the in-process loop (`pipeline.steps.loop`)
and the dvc.yaml files (`pipeline.dvcfile`) follow it.

A job is `demonstrate`, `ingest`, then per trial `fit -> plan -> execute -> evaluate` until a
trial succeeds or `trials.max` is reached (§6). Each step is the function of its name in its
own module, `pipeline/steps/<name>.py`; it is declared here with the job files it reads and
writes (`layout`'s paths) and the config keys it reads, which become its stage's deps, outs
and params. Standard library only: a DVC stage process reads these declarations before it
knows whether its trial runs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from pipeline.steps import layout
from pipeline.steps.layout import Trial

# The robot's keys its built MuJoCo world reads (`stages.execute.world.build_world`: the hand's
# limits, the model), and the estimator's pendulum length, which is the model's where null.
WORLD = ("robot.path", "robot.slider", "robot.hinge", "robot.actuator", "robot.physics_hz",
         "robot.hand", "robot.servo.lag_s", "robot.servo.force_limit_n", "robot.pendulum",
         "robot.estimator.length_m")
# Every trial step reads it: a trial beyond it does not run.
TRIALS = "trials.max"
# The user's files: the robot's model, which every step reads through its world, and the
# recordings or the video a demonstration comes from (keys of pipeline.config.user_files).
MODEL_FILE = ("robot.path",)
DEMO_FILES = ("demo.path", "demo.balance_path", "demo.video.path")


@dataclass(frozen=True)
class Step:
    """One step: its name (its function's and module's), what it reads and writes, its params.

    A trial step's `reads(k, prev)` and `writes(k)` take trial k and the one before; `earlier`
    is a file it reads of every trial before k (fit: their records); `carries` are the written
    files that hold the learner's state, which a trial that does not run takes from the trial
    before; `files` the config keys naming the user's files it reads. A job step's take no
    trial.
    """

    name: str
    reads: Callable[..., tuple[str, ...]]
    writes: Callable[..., tuple[str, ...]]
    params: tuple[str, ...]
    files: tuple[str, ...] = MODEL_FILE
    trial: bool = True
    earlier: Callable[[Trial], str] | None = None
    carries: tuple[Callable[[Trial], str], ...] = ()

    @property
    def module(self) -> str:
        """The module holding the step's function."""
        return f"pipeline.steps.{self.name}"


DEMONSTRATE = Step(
    "demonstrate", trial=False, reads=lambda: (), writes=lambda: (layout.DEMO,),
    files=(*DEMO_FILES, *MODEL_FILE),
    params=("seed", "capture", "smoothing",  # a user's recording is checked as ingest reads it
            "demo.path", "demo.balance_path", "demo.length_m", "demo.rescale",
            "demo.rescale_to_m", "demo.demonstrator", "demo.video",
            "feasibility",  # pumps=auto: the designed swing-up that fits the robot's hand
            *WORLD),  # §5: the balancing data are recorded with the robot's pendulum
)
INGEST = Step(
    "ingest", trial=False, reads=lambda: (layout.DEMO,),
    writes=lambda: (layout.INGEST, layout.trial(0)),
    params=("capture", "smoothing", "demo.path", "demo.length_m", "demo.rescale",
            "demo.rescale_to_m", "demo.demonstrator.length_m",
            "demo.demonstrator.pumps", "feasibility",  # the warning's line and its remedies
            "model.hand_from", *WORLD),  # a demonstration is rescaled to the robot's pendulum
)
FIT = Step(
    "fit", reads=lambda k, prev: (layout.BALANCING, layout.database(prev), layout.learner(prev)),
    earlier=layout.record,  # the servo seen in the trials so far
    writes=lambda k: (layout.model(k),),
    params=("model.kind", "model.angle_at", "model.window_frames", "model.lwr", "balance",
            "robot.estimator.calibrate_length", "robot.estimator.calibrate_tolerance",
            # the estimator's losses: the designer's, or fitted to the trials smoothed as
            # the model's are
            "robot.estimator.calibrate_losses", "robot.estimator.damping_per_s",
            "robot.estimator.friction_rad_s2", "robot.estimator.losses_window_frames",
            "robot.estimator.hand_from", "model.trial_smoother", "model.trial_smoothing",
            "model.trial_jerk_psd", "robot.vision.angle_noise_rad",
            "robot.vision.position_noise_m",
            *WORLD, TRIALS),
)
PLAN = Step(
    "plan", reads=lambda k, prev: (layout.DEMONSTRATION, layout.learner(prev),
                                   layout.database(prev), layout.model(k)),
    writes=lambda k: (layout.plan(k),),
    params=("planner", "capture", *WORLD, TRIALS),  # the world: the hand's limits
)
EXECUTE = Step(
    "execute", reads=lambda k, prev: (layout.learner(prev), layout.model(k), layout.plan(k)),
    writes=lambda k: (layout.record(k),),
    params=("seed", "capture", "success.hold_s", *WORLD, "robot.servo", "robot.vision",
            "robot.estimator", "robot.disturbance", TRIALS),
)
EVALUATE = Step(
    "evaluate", reads=lambda k, prev: (layout.DEMONSTRATION, layout.learner(prev),
                                       layout.database(prev), layout.model(k), layout.plan(k),
                                       layout.record(k)),
    writes=lambda k: (layout.evaluation(k), layout.learner(k), layout.database(k)),
    carries=(layout.learner, layout.database),
    params=("adjust", "success", "capture",
            "planner",  # the reported cost's Eq. 6 weights; adjust=auto replans
            "model.after_plan_s", "model.angle_at", "model.window_frames",
            "model.auto_residual_ratio", "model.trial_smoother", "model.trial_smoothing",
            "model.trial_jerk_psd", "robot.vision.angle_noise_rad",
            "robot.vision.position_noise_m",  # the trial's smoothing into training rows
            *WORLD, TRIALS),  # adjust=auto's replans
)
JOB_STEPS = (DEMONSTRATE, INGEST)
TRIAL_STEPS = (FIT, PLAN, EXECUTE, EVALUATE)
STEPS = {step.name: step for step in (*JOB_STEPS, *TRIAL_STEPS)}
