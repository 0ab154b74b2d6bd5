"""The robot as the stages see it: its description and its pendulum's length."""

from __future__ import annotations

import dataclasses

from pipeline.config import Config
from pipeline.project import user_path
from stages.execute.world import pendulum_length
from stages.robot import RobotSettings
from stages.vocabulary import PendulumLosses


def robot(config: Config, estimator_length_m: float | None = None,
          losses: PendulumLosses | None = None) -> RobotSettings:
    """The robot with a user's model file made absolute (relative paths are the project's),
    and the estimator pendulum's length and losses replaced where they were calibrated."""
    r = config.robot
    if r.path:
        r = dataclasses.replace(r, path=str(user_path(r.path)))
    if estimator_length_m is not None:
        r = dataclasses.replace(r, estimator=dataclasses.replace(r.estimator,
                                                                 length_m=estimator_length_m))
    if losses is not None:
        r = dataclasses.replace(r, estimator=dataclasses.replace(
            r.estimator, damping_per_s=losses.damping_per_s,
            friction_rad_s2=losses.friction_rad_s2))
    return r


def robot_pendulum_length(config: Config) -> float:
    """The robot's pendulum length (its Kalman filter's, or its model's I / (m l_c))."""
    return pendulum_length(robot(config))
