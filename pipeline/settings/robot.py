"""The robot as the stages see it: its description and its pendulum's length."""

from __future__ import annotations

import dataclasses

from pipeline.config import Config
from pipeline.project import user_path
from stages.execute.world import pendulum_length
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
