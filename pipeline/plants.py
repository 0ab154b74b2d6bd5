"""The plants of the robustness study and the sensitivity benchmark: their parameters, the
draws from the study's ranges, and a plant applied to a learner configuration's robot.

A plant scales the configuration's robot values (the rod length, tip mass, hinge friction and
damping, hand mass, vision noise) or replaces them (servo lag, vision delay); what the robot's
designer set a priori (the estimator's pendulum, the capture region, the balance weights, the
servo's feed-forward mass) stays nominal.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from pipeline.config import Config, PlantRanges, RobustnessConfig
from stages.errors import InputError
from stages.robot import DisturbanceSettings

PLANT_STREAM = 11  # the study seed's stream for the plants' draws


@dataclass(frozen=True)
class Plant:
    """One plant: its index, its job seed and its value of every range (drawn, or nominal but
    one in the sensitivity benchmark, `pipeline.sensitivity`); the parameters with defaults
    are the benchmark's only, the draws keep them nominal."""

    index: int
    seed: int
    length_scale: float
    tip_mass_scale: float
    friction_scale: float
    servo_lag_s: float
    vision_delay_s: float
    vision_noise_scale: float
    damping_scale: float = 1.0
    hand_mass_scale: float = 1.0  # the hand's own; the servo's feed-forward keeps the nominal
    # A push on the learned swing-up's balancing (`run_task`), not a change of the robot the
    # learner learns on: 0, none.
    kick_rad_s: float = 0.0
    kick_at_s: float = 0.0  # after the balance controller takes over

    def parameters(self) -> dict[str, float]:
        """The values of the draws' ranges by range name."""
        return {name: getattr(self, name) for name in DRAWN}

    def disturbance(self) -> DisturbanceSettings | None:
        """The kick as `robot.disturbance` (None: no kick)."""
        if not self.kick_rad_s:
            return None
        return DisturbanceSettings(times_s=[self.kick_at_s], kicks_rad_s=[self.kick_rad_s])


# The parameters the draws mode draws (conf/robustness.yaml `ranges`), in their order.
DRAWN = tuple(f.name for f in dataclasses.fields(PlantRanges))


def draw_plants(study: RobustnessConfig) -> list[Plant]:
    """The study's plants: plant i from its own stream of the seed, so the first M plants of
    a study are the same whatever its size."""
    plants = []
    for i in range(study.plants):
        rng = np.random.default_rng([study.seed, PLANT_STREAM, i])
        values = {name: float(rng.uniform(low, high)) for name, (low, high)
                  in study.ranges.as_items()}
        plants.append(Plant(index=i, seed=int(rng.integers(2**31 - 1)), **values))
    return plants


def apply_plant(config: Config, plant: Plant) -> Config:
    """The config with the plant's robot, its balancing demonstration and its job seed."""
    robot = config.robot
    if robot.path:
        raise InputError(f"config robot.path = {robot.path!r}: plants are drawn "
                         "around the robot built from conf/robot, expected null")
    p, v, hand, servo = robot.pendulum, robot.vision, robot.hand, robot.servo
    pendulum = dataclasses.replace(p, rod_length_m=p.rod_length_m * plant.length_scale,
                                   tip_mass_kg=p.tip_mass_kg * plant.tip_mass_scale,
                                   frictionloss_nm=p.frictionloss_nm * plant.friction_scale,
                                   damping_nms=p.damping_nms * plant.damping_scale)
    vision = dataclasses.replace(v, delay_s=plant.vision_delay_s,
                                 angle_noise_rad=v.angle_noise_rad * plant.vision_noise_scale,
                                 position_noise_m=v.position_noise_m * plant.vision_noise_scale)
    # The servo's feed-forward is the robot's controller: it keeps the mass it was set up for.
    assumed = hand.mass_kg if servo.feedforward_mass_kg is None else servo.feedforward_mass_kg
    servo = dataclasses.replace(servo, lag_s=plant.servo_lag_s, feedforward_mass_kg=assumed)
    hand = dataclasses.replace(hand, mass_kg=hand.mass_kg * plant.hand_mass_scale)
    robot = dataclasses.replace(robot, pendulum=pendulum, vision=vision, hand=hand, servo=servo)
    # §5: the balancing data are recorded with the robot's own pendulum.
    human = dataclasses.replace(config.demo.demonstrator,
                                balance_length_m=pendulum.effective_length_m)
    return dataclasses.replace(config, seed=plant.seed, robot=robot,
                               demo=dataclasses.replace(config.demo, demonstrator=human))
