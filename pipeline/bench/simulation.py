"""The executor against bare `mj_step` on the same model."""

from __future__ import annotations

import mujoco

from pipeline import io
from pipeline.bench.planning import PlanningCase
from pipeline.bench.timing import timed_side_by_side
from pipeline.seeds import TRIAL_SEED, rng_for
from pipeline.settings.execute import execution as execution_settings
from pipeline.settings.robot import robot as robot_settings
from pipeline.steps import layout
from stages.execute.trial import execute
from stages.execute.world import build_world
from stages.vocabulary import (
    FRAME_DT,
)


def bench_executor(case: PlanningCase, plan, repeats: int) -> dict:
    """Our executor (servo, vision, filter, switch logic) against bare mj_step on its model."""
    config = case.config
    balance = io.load_balance(case.job / layout.model(2))
    run = execution_settings(config)
    robot = robot_settings(config)
    world = build_world(robot)
    frames = plan.accel.size + int(round(run.balance_s / FRAME_DT))
    physics_steps = frames * world.substeps
    model, data = world.model, world.data

    def bare() -> None:
        """The same number of physics steps with nothing else."""
        world.reset()
        step = mujoco.mj_step
        for _ in range(physics_steps):
            step(model, data)

    (seconds, record), (bare_s, _) = timed_side_by_side(
        lambda: execute(robot, plan.accel, balance, run, rng_for(config, TRIAL_SEED, 2), world),
        bare, repeats)
    assert record.t.size - 1 == frames
    executor_rate, bare_rate = physics_steps / seconds, physics_steps / bare_s
    return {"executor_trial_ms": 1e3 * seconds, "executor_frames": frames,
            "executor_frames_per_s": frames / seconds,
            "executor_physics_steps_per_s": executor_rate,
            "mj_step_steps_per_s": bare_rate,
            "executor_vs_mj_step_ratio": executor_rate / bare_rate}
