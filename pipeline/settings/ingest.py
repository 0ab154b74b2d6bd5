"""The settings of ingestion: a demonstration's rescaling, the synthetic balancing data's
pendulum, the hand's limits a demonstration is checked against."""

from __future__ import annotations

from pipeline.config import Config
from pipeline.settings.robot import robot, robot_pendulum_length
from stages.execute.world import FORCE_SHARE, World, build_world
from stages.ingest.feasibility import HandLimits


def demo_pendulum_length(config: Config) -> float:
    """The length of the demonstrated swing-up's pendulum (Eq. 1's l of its dynamics)."""
    d = config.demo
    return d.demonstrator.length_m if d.length_m is None else d.length_m


def demo_length_ratio(config: Config) -> float:
    """How many times the demonstration's pendulum the one it is rescaled to is (1: none)."""
    d = config.demo
    if not d.rescale:
        return 1.0
    target = robot_pendulum_length(config) if d.rescale_to_m is None else d.rescale_to_m
    return target / demo_pendulum_length(config)


def balancing_length(config: Config) -> float:
    """The pendulum the synthetic balancing data are recorded with: the robot's (§5)."""
    human = config.demo.demonstrator
    return robot_pendulum_length(config) if human.balance_length_m is None \
        else human.balance_length_m


def hand_limits(config: Config, world: World | None = None) -> HandLimits:
    """What the robot's hand gives (from `world`, the robot's own, if given), and whence."""
    world = world or build_world(robot(config))
    if config.robot.hand.accel_limit_m_s2 is not None or world.force_limit is None:
        origin = "robot.hand.accel_limit_m_s2"
    else:
        origin = f"{FORCE_SHARE:.0%} of {world.force_limit:g} N over {world.moving_mass:.3g} kg"
    return HandLimits(accel=world.accel_limit, workspace=world.workspace, origin=origin)
