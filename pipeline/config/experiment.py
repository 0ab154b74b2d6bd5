"""The typed schema of one experiment's config (`conf/config.yaml` composed).

`conf/` is plain YAML and the single source of every value: DVC composes it without importing
project code, so the schema has no defaults of its own (each field is MISSING until the YAML
gives it). A field's bound is its metadata (`stages.bounds`), checked with the relations
between fields (`pipeline.config.relations`) when a config is loaded.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field
from enum import Enum
from typing import Any

from stages.bounds import NON_NEGATIVE, POSITIVE, SHARE, Bound, at_least, bounded
from stages.options import (
    AngleAt,
    ArrivalParameter,
    ArrivalTarget,
    BandwidthRule,
    FoldSplit,
    LocalForm,
    LwrInput,
    ModelHand,
    ModelKind,
    SearchUpdate,
    Strategy,
    TaskParameter,
    TrialSmoother,
)
from stages.robot import RobotSettings

# The synthetic demonstrator's choices of pumps: a count, or the fewest the robot allows.
AUTO_PUMPS = "auto"
PUMPS = (1, 2, AUTO_PUMPS)
POSITIVE_OR_INF = bounded(Bound(0.0, low_open=True, infinite_allowed=True))
FRACTION = bounded(Bound(0.0, 1.0))  # [0, 1]


@dataclass
class DemonstratorConfig:
    """The synthetic human demonstrator (`stages.ingest.demonstrator`)."""

    # 1, 2, or "auto": the fewest whose swing-up the robot's hand allows (checked by hand:
    # OmegaConf has no unions, and an Enum would record the counts as names).
    pumps: Any
    length_m: float = field(metadata=POSITIVE)
    hand_range_m: float = field(metadata=POSITIVE)
    balance_after_s: float = field(metadata=NON_NEGATIVE)
    balance_data_s: float = field(metadata=POSITIVE)
    balance_length_m: float | None = field(metadata=POSITIVE)  # null: the robot's pendulum
    balance_push_rad_s: float = field(metadata=NON_NEGATIVE)
    balance_hand_noise_m_s2: float = field(metadata=NON_NEGATIVE)
    angle_noise_rad: float = field(metadata=NON_NEGATIVE)
    position_noise_m: float = field(metadata=NON_NEGATIVE)
    pump_accel_m_s2: float | None = field(metadata=POSITIVE)


@dataclass
class VideoConfig:
    """A demonstration tracked from a video (`stages.ingest.video`)."""

    path: str | None
    # "#rrggbb" or [r, g, b]: OmegaConf has no union of str and list, so checked by hand
    hand_color: Any
    tip_color: Any
    marker_distance_m: float = field(metadata=POSITIVE)
    start_s: float | None = field(metadata=NON_NEGATIVE)
    end_s: float | None = field(metadata=POSITIVE)
    hue_tolerance_deg: float = field(metadata=bounded(Bound(0.0, 90.0, low_open=True)))
    min_saturation: float = field(metadata=FRACTION)
    min_value: float = field(metadata=FRACTION)
    min_area_px: int = field(metadata=at_least(1))
    max_lost_fraction: float = field(metadata=FRACTION)
    max_distance_variation: float = field(metadata=POSITIVE)


@dataclass
class FeasibilityConfig:
    """The check of a demonstration against the robot's hand (`stages.ingest.feasibility`)."""

    work_share: float = field(metadata=SHARE)


@dataclass
class DemoConfig:
    """The demonstration: a user's recordings, or the synthetic demonstrator's."""

    name: str
    path: str | None
    balance_path: str | None
    # The swing-up's pendulum; null: the demonstrator's.
    length_m: float | None = field(metadata=POSITIVE)
    rescale: bool  # Froude-rescale the swing-up to another pendulum (§7)
    rescale_to_m: float | None = field(metadata=POSITIVE)  # that pendulum; null: the robot's
    demonstrator: DemonstratorConfig
    video: VideoConfig


@dataclass
class BandwidthSearchConfig:
    """The nonparametric model's cross-validated bandwidth search."""

    multipliers: list[float] = field(metadata=POSITIVE_OR_INF)
    folds: int = field(metadata=at_least(2))
    sweeps: int = field(metadata=at_least(1))
    split: FoldSplit
    rule: BandwidthRule


@dataclass
class LwrConfig:
    """Locally weighted regression (§4): inputs, bandwidths, ridge, kernel cutoff, local form."""

    inputs: list[LwrInput]
    bandwidths: list[float] | None = field(metadata=POSITIVE_OR_INF)
    oversmoothing: float = field(metadata=POSITIVE)
    ridge: float = field(metadata=POSITIVE)
    cutoff: float = field(metadata=POSITIVE)
    local_form: LocalForm
    required: list[LwrInput]
    search: BandwidthSearchConfig


@dataclass
class ModelConfig:
    """The task model (§4) and how the robot's trials become its training data."""

    kind: ModelKind
    angle_at: AngleAt  # Eq. 1 (parametric)
    window_frames: int = field(metadata=at_least(1))  # Eq. 1 (parametric)
    trial_smoother: TrialSmoother
    trial_smoothing: float = field(metadata=POSITIVE)  # the spline's penalty
    trial_jerk_psd: list[float] = field(metadata=POSITIVE)  # white_jerk: (theta, x)
    after_plan_s: float = field(metadata=NON_NEGATIVE)
    hand_from: ModelHand
    auto_residual_ratio: float = field(metadata=bounded(Bound(1.0)))
    lwr: LwrConfig  # nonparametric


@dataclass
class StateWeights:
    """Weights on (theta, theta_dot, x, x_dot)."""

    theta: float = field(metadata=NON_NEGATIVE)
    theta_dot: float = field(metadata=NON_NEGATIVE)
    x: float = field(metadata=NON_NEGATIVE)
    x_dot: float = field(metadata=NON_NEGATIVE)


@dataclass
class SupportConfig:
    """The planner's penalty on leaving the model's training data (nonparametric)."""

    weight: float = field(metadata=NON_NEGATIVE)
    min_relative: float = field(metadata=POSITIVE)


@dataclass
class ArrivalConfig:
    """Where the planned swing-up ends (`stages.execute.catch_model`): the target, the task
    parameter and its values the catchable band is looked for along, and how long a pendulum
    may take to enter the capture region."""

    target: ArrivalTarget
    parameter: ArrivalParameter
    low: float
    high: float
    step: float = field(metadata=POSITIVE)
    wait_s: float = field(metadata=POSITIVE)


@dataclass
class PlannerConfig:
    """The swing-up planner (§6.1): spline knots, Eq. 6 weights, the hand's limits."""

    knot_spacing_frames: int = field(metadata=at_least(1))
    weights: StateWeights
    control_weight: float = field(metadata=NON_NEGATIVE)
    transition_weights: StateWeights
    workspace_margin_m: float = field(metadata=NON_NEGATIVE)
    workspace_weight: float = field(metadata=NON_NEGATIVE)
    braking_fraction: float = field(metadata=SHARE)
    catch_horizon_s: float = field(metadata=NON_NEGATIVE)
    max_iterations: int = field(metadata=at_least(1))
    support: SupportConfig
    step_weight: float = field(metadata=NON_NEGATIVE)
    arrival: ArrivalConfig


@dataclass
class StallConfig:
    """When model-based learning counts as stalled (§6.3)."""

    min_height_gain: float = field(metadata=NON_NEGATIVE)
    min_parameter_change: float = field(metadata=NON_NEGATIVE)
    min_plan_change: float = field(metadata=NON_NEGATIVE)


@dataclass
class SearchConfig:
    """A search's first value and step (bisection), its largest and smallest move (secant)."""

    initial: float = field(metadata=NON_NEGATIVE)
    step: float = field(metadata=NON_NEGATIVE)
    min_step: float = field(metadata=NON_NEGATIVE)
    slope: float = field(metadata=POSITIVE)  # the secant's, until two trials measure one


@dataclass
class AdjustConfig:
    """Direct task-level learning (§6.3): the searched parameter, its search, the stall rule."""

    strategy: Strategy
    update: SearchUpdate
    initial: float = field(metadata=NON_NEGATIVE)
    step: float = field(metadata=NON_NEGATIVE)
    min_step: float = field(metadata=NON_NEGATIVE)
    slope: float = field(metadata=POSITIVE)  # the secant's, until two trials measure one
    tolerance: float = field(metadata=NON_NEGATIVE)  # the secant's, in arrival energy
    candidates: dict[TaskParameter, SearchConfig]  # adjust=auto's
    stall: StallConfig


@dataclass
class TrackingConfig:
    """MLflow and Rerun tracking of a job."""

    enabled: bool
    uri: str | None
    experiment: str
    rerun: bool
    skip_finished: bool


@dataclass
class TrialsConfig:
    """How many trials before giving up."""

    max: int = field(metadata=at_least(1))


@dataclass
class CaptureConfig:
    """§5's capture region, where the balance controller takes over."""

    angle_rad: float = field(metadata=POSITIVE)
    velocity_rad_s: float = field(metadata=POSITIVE)


@dataclass
class HoldConfig:
    """The balance controller's Eq. 4 weights once the catch is over."""

    after_s: float = field(metadata=NON_NEGATIVE)
    q: list[float] = field(metadata=NON_NEGATIVE)


@dataclass
class BalanceConfig:
    """The balance controller (Eqs. 3-5): LQR weights for the catch and for holding the
    pendulum after it, whether it knows the servo, and Eq. 3's form."""

    q: list[float] = field(metadata=NON_NEGATIVE)
    r: float = field(metadata=POSITIVE)
    servo_model: bool
    hand_state_terms: bool
    hold: HoldConfig | None


@dataclass
class SmoothingConfig:
    """Smoothing-spline penalties of the demonstrations' states."""

    swing: float = field(metadata=POSITIVE)
    balance: float = field(metadata=POSITIVE)


@dataclass
class SuccessConfig:
    """What counts as a success: balanced this long within this angle."""

    hold_s: float = field(metadata=POSITIVE)
    angle_rad: float = field(metadata=POSITIVE)


@dataclass
class Config:
    """The whole experiment (the composed `conf/config.yaml`)."""

    seed: int = field(metadata=at_least(0))
    robot: RobotSettings
    demo: DemoConfig
    model: ModelConfig
    planner: PlannerConfig
    adjust: AdjustConfig
    tracking: TrackingConfig
    trials: TrialsConfig
    capture: CaptureConfig
    balance: BalanceConfig
    smoothing: SmoothingConfig
    success: SuccessConfig
    feasibility: FeasibilityConfig

    def as_dict(self) -> dict[str, Any]:
        """The config as plain nested dicts (what summary.json and MLflow params carry)."""
        return plain(asdict(self))

    def digest(self) -> str:
        """A short hash of the config: identical configs give identical digests."""
        text = json.dumps(self.as_dict(), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def job_name(self) -> str:
        """A run name from the user's choices (see `job_name`)."""
        return job_name(self.as_dict())




def plain(value: Any) -> Any:
    """A validated value as plain data: Enums as their values, nested dicts and lists kept."""
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, dict):
        return {plain(k): plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [plain(v) for v in value]
    return value



def job_name(config: dict[str, Any]) -> str:
    """A job's name from its choices, e.g. parametric-one_pump-delta_theta-default-seed0.

    Takes the plain config (as summary.json carries it), so readers of finished jobs share it.
    """
    parts = [config["model"]["kind"], config["demo"]["name"], config["adjust"]["strategy"],
             config["robot"]["name"]]
    return "-".join(str(p) for p in parts) + f"-seed{config['seed']}"
