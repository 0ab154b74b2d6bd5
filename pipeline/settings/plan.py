"""The planner's settings: its config, the hand's limits from the robot, the catch."""

from __future__ import annotations

import numpy as np

from pipeline.config import Config, plain
from pipeline.settings.robot import robot
from pipeline.settings.task import reward
from stages.execute.catch_model import CatchModel
from stages.execute.world import build_world
from stages.fit.closed_loop import catch_hand_response
from stages.plan.settings import PlannerSettings
from stages.plan.support import DataSupport
from stages.vocabulary import FRAME_DT, BalancePolicy, PendulumLosses


def planner(config: Config, balance: BalancePolicy | None = None) -> PlannerSettings:
    """The planner's settings, the hand's limits from the robot's model, and with `balance`
    the hand's motion in its catch (over `planner.catch_horizon_s`)."""
    p = config.planner
    world = build_world(robot(config))
    catch = ()
    if balance is not None and p.catch_horizon_s > 0:
        frames = round(p.catch_horizon_s / FRAME_DT)
        catch = tuple(map(tuple, catch_hand_response(balance, frames).tolist()))
    return PlannerSettings(
        knot_spacing_frames=p.knot_spacing_frames, reward=reward(config),
        workspace_m=world.workspace, workspace_margin_m=p.workspace_margin_m,
        workspace_weight=p.workspace_weight, accel_limit=world.accel_limit,
        braking_accel=p.braking_fraction * world.accel_limit,
        max_iterations=p.max_iterations, capture_angle=config.capture.angle_rad,
        capture_velocity=config.capture.velocity_rad_s,
        support=DataSupport(weight=p.support.weight, min_relative=p.support.min_relative),
        step_weight=p.step_weight, catch_response=catch,
    )


def arrival_values(config: Config) -> tuple[str, np.ndarray] | None:
    """The task parameter and its values the catchable band is looked for along
    (`planner.arrival`); None where the plan ends at the demonstrated transition."""
    a = config.planner.arrival
    if plain(a.target) != "catchable":
        return None
    count = int(round((a.high - a.low) / a.step)) + 1
    return plain(a.parameter), np.round(a.low + a.step * np.arange(count), 9)


def catch_model(config: Config, balance: BalancePolicy, length: float,
                losses: PendulumLosses) -> CatchModel:
    """The learner's model of its catch: its balance policy, the estimator's pendulum (length
    and losses, as trial k's fit calibrated them), the hand's limits from the robot's model,
    the capture region and the success criterion."""
    world = build_world(robot(config))
    return CatchModel(policy=balance, length=length, losses=losses, workspace=world.workspace,
                      accel_limit=world.accel_limit, capture_angle=config.capture.angle_rad,
                      capture_velocity=config.capture.velocity_rad_s,
                      success_angle=config.success.angle_rad, hold_s=config.success.hold_s,
                      wait_s=config.planner.arrival.wait_s)
