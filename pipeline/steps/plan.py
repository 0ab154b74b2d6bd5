"""Step `plan`: imitation on trial 1, then the swing-up optimised on the learned model."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.config import Config
from pipeline.settings.plan import arrival_values, catch_model
from pipeline.settings.plan import planner as planner_settings
from pipeline.steps import layout
from stages.execute.catch_model import Arrival, catch_band
from stages.plan.settings import PlannerSettings
from stages.plan.swing_up import imitation_plan, plan_swing_up
from stages.plan.target import adjusted_target
from stages.task import START, arrival_energy
from stages.vocabulary import (
    ArrivalBand,
    Demonstration,
    LearnerState,
    Plan,
    Target,
    TaskModel,
    task_parameters,
)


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
    k - 1, trial k's model and its training rows, the hand motion of the last trial, the
    estimator's pendulum length, and the band of arrivals the catch takes (None: the plan
    ends at the demonstrated transition)."""

    demo: Demonstration
    learner: LearnerState
    model: TaskModel
    rows: np.ndarray
    last_accel: np.ndarray
    settings: PlannerSettings
    length: float
    band: ArrivalBand | None

    def target(self, parameters: dict[str, float]) -> Target:
        """The target these task parameters adjust: the demonstration at the band's centre,
        the searched values added (`stages.plan.target.adjusted_target`)."""
        base = {"c": 0.0, "delta_theta": 0.0}
        if self.band is not None and self.band.centre is not None:
            base[self.band.parameter] = self.band.centre
        adjusted = {name: value + base.get(name, 0.0) for name, value in parameters.items()}
        target = adjusted_target(self.demo, **adjusted)
        aim = arrival_energy(adjusted_target(self.demo, **base).states[-1], self.length)
        return dataclasses.replace(target, base_c=base["c"], base_delta_theta=base["delta_theta"],
                                   aim_energy=aim, band=self.band)

    def replan(self, parameters: dict[str, float]) -> Plan:
        """Trial k's plan (the model's) for the target these task parameters adjust."""
        return plan_swing_up(self.model, self.target(parameters), START, self.settings,
                             self.rows, self.last_accel)


def arrivals(demo: Demonstration, parameter: str, values: np.ndarray
             ) -> list[tuple[float, Arrival]]:
    """The end of the demonstration adjusted by each value of a task parameter as an arrival:
    its state, and its hand's last accelerations as the servo's
    (`stages.execute.catch_model.Arrival`)."""
    family = []
    for value in values:
        target = adjusted_target(demo, **{parameter: float(value)})
        last, before = float(target.accel[-1]), float(target.accel[-2])
        family.append((float(value), Arrival(target.states[-1], (last, before), last)))
    return family


def planning_inputs(config: Config, job: Path, k: int) -> PlanningInputs:
    """The inputs of trial k's plan, read from the job's files; for a planned trial with
    `planner.arrival.target=catchable`, the band of values of `planner.arrival.parameter`
    whose arrivals trial k's model of its catch takes (`stages.execute.catch_model`)."""
    job = Path(job)
    demo = io.load_demonstration(job / layout.DEMONSTRATION)
    learner = io.load_learner(job / layout.learner(k - 1))
    last = demo.swing_accel if learner.last_plan is None else np.array(learner.last_plan)
    model_path = job / layout.model(k)
    model, balance = io.load_model(model_path), io.load_balance(model_path)
    length = io.load_estimator_length(model_path)
    along = arrival_values(config)
    band = None
    if model.n_frames and along is not None:
        catch = catch_model(config, balance, length, io.load_estimator_losses(model_path))
        band = catch_band(catch, along[0], arrivals(demo, *along))
    return PlanningInputs(
        demo=demo, learner=learner, model=model,
        rows=io.read_npz(job / layout.database(k - 1))["rows"], last_accel=last,
        settings=planner_settings(config, balance), length=length, band=band)
