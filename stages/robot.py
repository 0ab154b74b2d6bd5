"""The robot's description (§3): hand, servo, pendulum, vision and Kalman estimator settings.

The `robot` config node is validated straight into these dataclasses, so each field and its
bound is written once; their values live in `conf/robot/*.yaml`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from stages.bounds import FRACTION, NON_NEGATIVE, POSITIVE


class HandSignal(StrEnum):
    """Which hand motion drives a model: what the hand really did, or what it was told."""

    encoders = "encoders"
    commands = "commands"


@dataclass
class HandSettings:
    """The hand on its slider; null limits come from a user's model file (`robot.path`)."""

    mass_kg: float = field(metadata=POSITIVE)
    workspace_m: float | None = field(metadata=POSITIVE)
    accel_limit_m_s2: float | None = field(metadata=POSITIVE)


@dataclass
class ServoSettings:
    """The hand's servo: PD gains, the actuator's first-order lag and its force limit."""

    kp: float = field(metadata=POSITIVE)
    kv: float = field(metadata=POSITIVE)
    lag_s: float = field(metadata=NON_NEGATIVE)
    force_limit_n: float | None = field(metadata=POSITIVE)
    # The hand mass the built robot's feed-forward assumes (null: hand.mass_kg, the hand's own).
    feedforward_mass_kg: float | None = field(metadata=POSITIVE)


@dataclass
class PendulumSettings:
    """A rod with a ball at its tip, on a hinge with viscous and dry friction."""

    rod_length_m: float = field(metadata=POSITIVE)
    rod_mass_kg: float = field(metadata=POSITIVE)
    tip_mass_kg: float = field(metadata=NON_NEGATIVE)
    tip_radius_m: float = field(metadata=POSITIVE)
    damping_nms: float = field(metadata=NON_NEGATIVE)
    frictionloss_nm: float = field(metadata=NON_NEGATIVE)
    air_density_kg_m3: float = field(metadata=NON_NEGATIVE)

    @property
    def effective_length_m(self) -> float:
        """Length of the equivalent point-mass pendulum, I / (m l_c) about the hinge."""
        rod, tip, length = self.rod_mass_kg, self.tip_mass_kg, self.rod_length_m
        inertia = rod * length**2 / 3 + tip * length**2
        return inertia / (rod * length / 2 + tip * length)


@dataclass
class VisionSettings:
    """The 60 Hz camera: its delay, its noise, and whether the estimate is predicted forward."""

    delay_s: float = field(metadata=NON_NEGATIVE)
    angle_noise_rad: float = field(metadata=NON_NEGATIVE)
    position_noise_m: float = field(metadata=NON_NEGATIVE)
    predict_forward: bool


@dataclass
class EstimatorSettings:
    """The Kalman filter's idealised pendulum, its losses and noise, and the hand signal
    driving it."""

    length_m: float | None = field(metadata=POSITIVE)  # null: the model's own I / (m l_c)
    calibrate_length: bool
    calibrate_tolerance: float = field(metadata=FRACTION)
    damping_per_s: float = field(metadata=NON_NEGATIVE)
    friction_rad_s2: float = field(metadata=NON_NEGATIVE)
    calibrate_losses: bool
    losses_window_frames: int = field(metadata=POSITIVE)
    accel_noise: float = field(metadata=POSITIVE)
    angular_accel_noise: float = field(metadata=POSITIVE)
    hand_from: HandSignal


@dataclass
class DisturbanceSettings:
    """Impulses on the balancing pendulum: `times_s[i]` after the balance controller takes
    over, its angular velocity theta_dot jumps by `kicks_rad_s[i]` (empty lists: none)."""

    times_s: list[float] = field(metadata=NON_NEGATIVE)
    kicks_rad_s: list[float]


@dataclass
class RobotSettings:
    """The whole robot: built from these values, or a user's MJCF file (`path`)."""

    name: str
    path: str | None  # a MuJoCo model of the user's instead of the built one
    slider: str  # in that model: the hand's slide joint,
    hinge: str  # the pendulum's hinge,
    actuator: str | None  # and the slider's actuator (null: the only one on it)
    physics_hz: int = field(metadata=POSITIVE)
    hand: HandSettings
    servo: ServoSettings
    pendulum: PendulumSettings
    vision: VisionSettings
    estimator: EstimatorSettings
    disturbance: DisturbanceSettings
