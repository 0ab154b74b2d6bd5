"""The typed schema of the robustness study's config (`conf/robustness.yaml` composed):
`python -m pipeline.robustness`, its drawn plants and its sensitivity benchmark."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields
from enum import StrEnum
from typing import Any

from pipeline.config.experiment import plain
from stages.bounds import NON_NEGATIVE, POSITIVE, SHARE, at_least


@dataclass
class PlantRanges:
    """Ranges the study's plants are drawn from, uniformly (conf/robustness.yaml `ranges`).

    Scales multiply the learner configuration's own robot values; the others are absolute.
    """

    length_scale: list[float] = field(metadata=POSITIVE)
    tip_mass_scale: list[float] = field(metadata=NON_NEGATIVE)
    friction_scale: list[float] = field(metadata=NON_NEGATIVE)
    servo_lag_s: list[float] = field(metadata=NON_NEGATIVE)
    vision_delay_s: list[float] = field(metadata=NON_NEGATIVE)
    vision_noise_scale: list[float] = field(metadata=POSITIVE)

    def as_items(self) -> list[tuple[str, list[float]]]:
        """(name, [low, high]) of every range, in the order plants draw them."""
        return [(f.name, getattr(self, f.name)) for f in fields(self)]


@dataclass
class CemConfig:
    """The model-free baseline: the cross-entropy method on the planner's spline knots."""

    population: int = field(metadata=at_least(2))  # candidates (real trials) per generation
    elites: int = field(metadata=at_least(1))  # the best of a generation, the next mean's
    sigma_m_s2: float = field(metadata=POSITIVE)  # initial standard deviation of every knot
    std_smoothing: float = field(metadata=SHARE)  # weight of the elites' spread in the next


@dataclass
class LargeBudgetConfig:
    """The cross-entropy method again with a larger budget, on the first `plants` plants."""

    plants: int = field(metadata=at_least(0))
    trials: int = field(metadata=at_least(1))
    population: int = field(metadata=at_least(2))
    elites: int = field(metadata=at_least(1))


class StudyMode(StrEnum):
    """What `python -m pipeline.robustness` runs: plants drawn from the ranges, or one plant
    parameter varied at a time (the sensitivity benchmark)."""

    draws = "draws"
    sensitivity = "sensitivity"


@dataclass
class SensitivityValues:
    """The sensitivity benchmark's criteria: each one's values, every other parameter nominal
    (an empty list skips the criterion). Scales and absolute values as in `PlantRanges`;
    `kick_rad_s`: the disturbance, an impulse on the balancing pendulum's theta_dot."""

    length_scale: list[float] = field(metadata=POSITIVE)
    tip_mass_scale: list[float] = field(metadata=NON_NEGATIVE)
    friction_scale: list[float] = field(metadata=NON_NEGATIVE)
    damping_scale: list[float] = field(metadata=NON_NEGATIVE)
    hand_mass_scale: list[float] = field(metadata=POSITIVE)
    servo_lag_s: list[float] = field(metadata=NON_NEGATIVE)
    vision_delay_s: list[float] = field(metadata=NON_NEGATIVE)
    vision_noise_scale: list[float] = field(metadata=POSITIVE)
    kick_rad_s: list[float]

    def as_items(self) -> list[tuple[str, list[float]]]:
        """(criterion, values) of every criterion that has values, in the config's order."""
        return [(f.name, getattr(self, f.name)) for f in fields(self) if getattr(self, f.name)]


@dataclass
class SensitivityConfig:
    """The sensitivity benchmark (conf/robustness.yaml `sensitivity`, `mode=sensitivity`)."""

    seeds: int = field(metadata=at_least(1))  # job seeds per value: seed, seed + 1, ...
    kick_at_s: float = field(metadata=NON_NEGATIVE)  # the kick's time after the take-over
    values: SensitivityValues


@dataclass
class RobustnessConfig:
    """The robustness study over drawn plants (the composed conf/robustness.yaml)."""

    mode: StudyMode
    plants: int = field(metadata=at_least(1))
    seed: int = field(metadata=at_least(0))
    n_jobs: int
    trials: int = field(metadata=at_least(1))
    ranges: PlantRanges
    learners: dict[str, list[str]]
    cem: CemConfig
    large: LargeBudgetConfig
    sensitivity: SensitivityConfig

    def as_dict(self) -> dict[str, Any]:
        """The study's config as plain nested dicts (what robustness.json carries)."""
        return plain(asdict(self))


