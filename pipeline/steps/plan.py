"""Step `plan`: imitation on trial 1, then the swing-up optimised on the learned model."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.config import Config
from pipeline.settings.plan import planner as planner_settings
from pipeline.steps import layout
from stages.plan.settings import PlannerSettings
from stages.plan.swing_up import imitation_plan, plan_swing_up
from stages.plan.target import adjusted_target
from stages.task import START
from stages.vocabulary import Demonstration, LearnerState, Plan, TaskModel, task_parameters


def plan(config: Config, job: Path, k: int) -> None:
    """Trial k's plan.npz."""
    inputs = planning_inputs(config, job, k)
    if inputs.model.n_frames == 0:
        result = imitation_plan(adjusted_target(inputs.demo,
                                                **task_parameters(inputs.learner)))
    else:
        result = inputs.replan(task_parameters(inputs.learner))
    io.save_plan(Path(job) / layout.plan(k), result)


@dataclass(frozen=True)
class PlanningInputs:
    """What trial k's plan is made from: the demonstration, the learner state after trial
    k - 1, trial k's model and its training rows, and the hand motion of the last trial."""

    demo: Demonstration
    learner: LearnerState
    model: TaskModel
    rows: np.ndarray
    last_accel: np.ndarray
    settings: PlannerSettings

    def replan(self, parameters: dict[str, float]) -> Plan:
        """Trial k's plan (the model's) for the target these task parameters adjust."""
        return plan_swing_up(self.model, adjusted_target(self.demo, **parameters), START,
                             self.settings, self.rows, self.last_accel)


def planning_inputs(config: Config, job: Path, k: int) -> PlanningInputs:
    """The inputs of trial k's plan, read from the job's files."""
    job = Path(job)
    demo = io.load_demonstration(job / layout.DEMONSTRATION)
    learner = io.load_learner(job / layout.learner(k - 1))
    last = demo.swing_accel if learner.last_plan is None else np.array(learner.last_plan)
    model_path = job / layout.model(k)
    return PlanningInputs(
        demo=demo, learner=learner, model=io.load_model(model_path),
        rows=io.read_npz(job / layout.database(k - 1))["rows"], last_accel=last,
        settings=planner_settings(config, io.load_balance(model_path)))
