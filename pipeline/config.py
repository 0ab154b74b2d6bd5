"""The typed schema of `conf/`, and loading a composed config into it.

`conf/` is plain YAML and the single source of every value: DVC composes it without importing
project code, so the schema has no defaults of its own (each field is MISSING until the YAML
gives it). Validation turns a composed config into these dataclasses: OmegaConf checks types,
unknown keys and Enum choices, the fields' bounds (`stages.bounds`) and the relations between
fields below are checked here, and every failure is one line naming the field.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, fields, is_dataclass
from enum import Enum, StrEnum
from pathlib import Path
from typing import Any

import yaml
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from pipeline.colors import parse_color
from pipeline.project import PROJECT_ROOT
from stages.bounds import NON_NEGATIVE, POSITIVE, SHARE, Bound, at_least, bounded
from stages.options import (
    AngleAt,
    BandwidthRule,
    FoldSplit,
    LocalForm,
    LwrInput,
    ModelHand,
    ModelKind,
    Strategy,
    TaskParameter,
    TrialSmoother,
)
from stages.robot import RobotSettings
from stages.vocabulary import SLOWEST_C, InputError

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


@dataclass
class StallConfig:
    """When model-based learning counts as stalled (§6.3)."""

    min_height_gain: float = field(metadata=NON_NEGATIVE)
    min_parameter_change: float = field(metadata=NON_NEGATIVE)
    min_plan_change: float = field(metadata=NON_NEGATIVE)


@dataclass
class SearchConfig:
    """A binary search's first value and step."""

    initial: float = field(metadata=NON_NEGATIVE)
    step: float = field(metadata=NON_NEGATIVE)


@dataclass
class AdjustConfig:
    """Direct task-level learning (§6.3): the searched parameter, its search, the stall rule."""

    strategy: Strategy
    initial: float = field(metadata=NON_NEGATIVE)
    step: float = field(metadata=NON_NEGATIVE)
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


# ---------------------------------------------------------------------------------------------
# The robustness study (`python -m pipeline.robustness`, conf/robustness.yaml)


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


# ---------------------------------------------------------------------------------------------
# Relations between fields, which a field's own type and bound cannot say


def _refuse(name: str, value: Any, expected: str) -> None:
    """Raise the one-line error for a field."""
    raise InputError(f"config {name} = {value!r}: expected {expected}")


def _check_search(name: str, parameter: str, initial: float) -> None:
    """A search on c starts at -initial after an overshoot; the pace 1 + c t / T needs c > -1/2."""
    if parameter == TaskParameter.c and not initial < -SLOWEST_C:
        _refuse(f"{name}.initial", initial, f"a value below {-SLOWEST_C:g} for c")


def _experiment_relations(config: Config, node: str = "") -> None:
    """Relations within one experiment's config."""
    robot, demo, lwr, adjust = config.robot, config.demo, config.model.lwr, config.adjust
    if robot.physics_hz % 60:
        _refuse("robot.physics_hz", robot.physics_hz, "a positive multiple of 60")
    for name in ("workspace_m", "accel_limit_m_s2"):
        if getattr(robot.hand, name) is None and not robot.path:
            _refuse(f"robot.hand.{name}", None,
                    "a value > 0 (null, the model's own, needs a model file robot.path)")
    pumps = demo.demonstrator.pumps
    if pumps not in PUMPS or isinstance(pumps, bool | float):
        _refuse("demo.demonstrator.pumps", pumps, "1, 2 or auto (the fewest the robot allows)")
    if demo.rescale and (demo.path or demo.video.path) and demo.length_m is None:
        _refuse("demo.length_m", None, "the length [m] of the pendulum in demo.path or "
                "demo.video.path to rescale its swing-up (demo.rescale)")
    _video_relations(demo)
    if [name for name in lwr.required if name not in lwr.inputs]:
        _refuse("model.lwr.required", plain(lwr.required), f"inputs of model.lwr.inputs "
                f"({', '.join(plain(lwr.inputs))})")
    if not lwr.search.multipliers:
        _refuse("model.lwr.search.multipliers", [], "values > 0")
    if lwr.required and not any(math.isfinite(m) for m in lwr.search.multipliers):
        _refuse("model.lwr.search.multipliers", lwr.search.multipliers,
                "a finite one for the required inputs (model.lwr.required)")
    if lwr.bandwidths is not None and len(lwr.bandwidths) != len(LwrInput):
        _refuse("model.lwr.bandwidths", lwr.bandwidths,
                f"{len(LwrInput)} entries ({', '.join(LwrInput)})")
    if len(config.model.trial_jerk_psd) != 2:
        _refuse("model.trial_jerk_psd", config.model.trial_jerk_psd, "2 entries (theta, x)")
    kicks = robot.disturbance
    if len(kicks.kicks_rad_s) != len(kicks.times_s):
        _refuse("robot.disturbance.kicks_rad_s", kicks.kicks_rad_s,
                f"one kick per time of robot.disturbance.times_s ({len(kicks.times_s)})")
    if len(config.balance.q) != 4:
        _refuse("balance.q", config.balance.q, "4 entries (theta, theta_dot, x, x_dot)")
    if config.balance.hold is not None and len(config.balance.hold.q) != 4:
        _refuse("balance.hold.q", config.balance.hold.q, "4 entries (theta, theta_dot, x, x_dot)")
    _check_search("adjust", adjust.strategy, adjust.initial)
    if adjust.strategy == Strategy.auto and not adjust.candidates:
        _refuse("adjust.candidates", {}, "task parameters for adjust=auto to choose from "
                f"({', '.join(TaskParameter)})")
    if adjust.strategy != Strategy.auto and adjust.candidates:
        _refuse("adjust.candidates", plain(asdict(adjust)["candidates"]),
                f"none: only adjust.strategy=auto chooses among candidates, not {adjust.strategy}")
    for parameter, search in adjust.candidates.items():
        _check_search(f"adjust.candidates.{parameter}", parameter, search.initial)
    _tracking_relations(config.tracking, "tracking")


def _video_relations(demo: DemoConfig) -> None:
    """A video or a CSV swing-up, not both; marker colours in one of their two forms; a trim
    that keeps something."""
    video = demo.video
    if video.path and demo.path:
        _refuse("demo.video.path", video.path, f"null when demo.path is given ({demo.path}): "
                "one swing-up, from a CSV or a video")
    for name in ("hand_color", "tip_color"):
        if parse_color(getattr(video, name)) is None:
            _refuse(f"demo.video.{name}", plain(getattr(video, name)),
                    "a colour '#rrggbb' or [r, g, b] with 0-255 integers")
    if video.start_s is not None and video.end_s is not None and video.end_s <= video.start_s:
        _refuse("demo.video.end_s", video.end_s, f"a time after demo.video.start_s "
                f"({video.start_s})")


def _tracking_relations(tracking: TrackingConfig, node: str = "") -> None:
    """A tracking URI names its scheme."""
    if tracking.uri is not None and "://" not in tracking.uri:
        _refuse(f"{node + '.' if node else ''}uri", tracking.uri,
                "a URI such as http://127.0.0.1:5000 or sqlite:///path/to/mlflow.db")


def _study_relations(study: RobustnessConfig, node: str = "") -> None:
    """Relations within the robustness study's config."""
    for name, bounds in study.ranges.as_items():
        if len(bounds) != 2 or not bounds[0] <= bounds[1]:
            _refuse(f"ranges.{name}", bounds, "[low, high] with low <= high")
    for name, budget in (("cem", study.cem), ("large", study.large)):
        if budget.elites >= budget.population:
            _refuse(f"{name}.elites", budget.elites,
                    f"fewer than {name}.population ({budget.population})")
    if study.n_jobs == 0 or study.n_jobs < -1:
        _refuse("n_jobs", study.n_jobs, "-1 (all cores) or a count >= 1")
    if not study.learners:
        _refuse("learners", {}, "at least one learner configuration (name: [overrides])")
    if study.mode == StudyMode.sensitivity and not study.sensitivity.values.as_items():
        _refuse("sensitivity.values", {}, "values for at least one criterion")


# The relations of each schema a config is validated against (whole, or one node of it).
RELATIONS: dict[type, Callable[[Any, str], None]] = {
    Config: _experiment_relations, RobustnessConfig: _study_relations,
    TrackingConfig: _tracking_relations,
}


# ---------------------------------------------------------------------------------------------
# Loading


def plain(value: Any) -> Any:
    """A validated value as plain data: Enums as their values, nested dicts and lists kept."""
    if isinstance(value, Enum):
        return value.value
    if isinstance(value, dict):
        return {plain(k): plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [plain(v) for v in value]
    return value


def _check_bounds(node: Any, name: str) -> None:
    """Every number of a validated dataclass tree finite and inside its field's bound."""
    for f in fields(node):
        value, where = getattr(node, f.name), f"{name}.{f.name}" if name else f.name
        if is_dataclass(value):
            _check_bounds(value, where)
            continue
        if isinstance(value, dict):
            for key, item in value.items():
                if is_dataclass(item):
                    _check_bounds(item, f"{where}.{plain(key)}")
            continue
        bound = f.metadata.get("bound")
        items = [(f"{where}[{i}]", v) for i, v in enumerate(value)] if isinstance(value, list) \
            else [(where, value)]
        for item_name, item in items:
            if isinstance(item, bool) or not isinstance(item, int | float):
                continue
            if item == math.inf and bound is not None and bound.infinite_allowed:
                continue
            if not math.isfinite(item):
                _refuse(item_name, item, "a finite number")
            if bound is not None and not bound.admits(item):
                kind = "an integer" if isinstance(item, int) else "a value"
                _refuse(item_name, item, bound.describe().replace("a value", kind, 1))


def validate(raw: Any, schema: type = Config, node: str = "") -> Any:
    """Validate a composed config (DictConfig or plain dict) against the schema (a dataclass);
    `node` is where it sits in the whole config (e.g. "tracking"), for the error's key."""
    if not isinstance(raw, dict):
        # Drop the hydra node before resolving: outside a job, ${hydra.job.num} has no value.
        raw = OmegaConf.masked_copy(raw, [k for k in raw if k != "hydra"])
        raw = OmegaConf.to_container(raw, resolve=True)
    container = {k: v for k, v in raw.items() if k != "hydra"}
    try:
        merged = OmegaConf.merge(OmegaConf.structured(schema), container)
        config = OmegaConf.to_object(merged)
    except OmegaConfBaseException as error:
        key = getattr(error, "full_key", None) or "?"
        message = str(error).splitlines()[0]
        raise InputError(f"config {node + '.' if node else ''}{key}: {message}") from None
    assert isinstance(config, schema)
    _check_bounds(config, node)
    if schema in RELATIONS:
        RELATIONS[schema](config, node)
    return config


def load_params(path: Path | str) -> Config:
    """Load and validate a composed config file such as `params.yaml`."""
    path = Path(path)
    try:
        raw = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as error:
        raise InputError(f"{path}: cannot read a YAML config ({error})") from None
    if not isinstance(raw, dict):
        raise InputError(f"{path}: expected a mapping of config groups")
    return validate(raw)


def compose(overrides: list[str] | None = None) -> Config:
    """Compose `conf/` with Hydra overrides and validate it (tests, tools, DVC entry points)."""
    return validate(compose_raw("config", overrides))


def compose_robustness(overrides: list[str] | None = None) -> RobustnessConfig:
    """Compose conf/robustness.yaml with Hydra overrides and validate it."""
    return validate(compose_raw("robustness", overrides), RobustnessConfig)


def compose_raw(name: str, overrides: list[str] | None = None) -> Any:
    """The config `name` of `conf/` composed by Hydra with the overrides (unvalidated)."""
    # Hydra's import costs a DVC stage process, which reads params.yaml, half a second for nothing.
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.errors import HydraException

    try:
        with initialize_config_dir(str(PROJECT_ROOT / "conf"), version_base="1.3"):
            return hydra_compose(name, overrides=overrides or [])
    except (HydraException, OmegaConfBaseException) as error:
        raise InputError(f"config: {str(error).splitlines()[0]}") from None


def group_options(group: str) -> list[str]:
    """The options of config group `group` (e.g. `hydra/launcher`) in conf/ and Hydra's plugins;
    [] for a group that does not exist."""
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    with initialize_config_dir(str(PROJECT_ROOT / "conf"), version_base="1.3"):
        return sorted(GlobalHydra.instance().config_loader().get_group_options(group))


def job_name(config: dict[str, Any]) -> str:
    """A job's name from its choices, e.g. parametric-one_pump-delta_theta-default-seed0.

    Takes the plain config (as summary.json carries it), so readers of finished jobs share it.
    """
    parts = [config["model"]["kind"], config["demo"]["name"], config["adjust"]["strategy"],
             config["robot"]["name"]]
    return "-".join(str(p) for p in parts) + f"-seed{config['seed']}"
