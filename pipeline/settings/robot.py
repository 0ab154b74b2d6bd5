"""The robot as the stages see it: its description, its pendulum's length, its hand's limits."""

from __future__ import annotations

import dataclasses

from pipeline.config import Config
from pipeline.project import user_path
from stages.execute.world import FORCE_SHARE, World, build_world, pendulum_length
from stages.ingest.feasibility import HandLimits
from stages.robot import RobotSettings


def robot(config: Config, estimator_length_m: float | None = None) -> RobotSettings:
    """The robot with a user's model file made absolute (relative paths are the project's),
    and the estimator's pendulum length replaced where it was calibrated."""
    r = config.robot
    if r.path:
        r = dataclasses.replace(r, path=str(user_path(r.path)))
    if estimator_length_m is not None:
        r = dataclasses.replace(r, estimator=dataclasses.replace(r.estimator,
                                                                 length_m=estimator_length_m))
    return r


def robot_pendulum_length(config: Config) -> float:
    """The robot's pendulum length (its Kalman filter's, or its model's I / (m l_c))."""
    return pendulum_length(robot(config))


def hand_limits(config: Config, world: World | None = None) -> HandLimits:
    """What the robot's hand gives (from `world`, the robot's own, if given), and whence."""
    world = world or build_world(robot(config))
    if config.robot.hand.accel_limit_m_s2 is not None or world.force_limit is None:
        origin = "robot.hand.accel_limit_m_s2"
    else:
        origin = f"{FORCE_SHARE:.0%} of {world.force_limit:g} N over {world.moving_mass:.3g} kg"
    return HandLimits(accel=world.accel_limit, workspace=world.workspace, origin=origin)
