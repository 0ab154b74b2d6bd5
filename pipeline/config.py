"""Configuration: the schema of `conf/` as dataclasses, loading and validation.

`conf/` is plain YAML (DVC composes it without importing project code); the code validates a
composed config against these dataclasses when it loads it, so a wrong type, an unknown key or
an impossible value fails with one line naming the field.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from omegaconf import MISSING

from stages.execute.robot import RobotSettings
from stages.vocabulary import LWR_INPUTS, SLOWEST_C, TASK_PARAMETERS, InputError

PROJECT_ROOT = Path(__file__).resolve().parent.parent


def project_commit() -> str | None:
    """The project's git commit (short hash), None outside a repository."""
    import subprocess

    try:
        done = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=PROJECT_ROOT,
                              capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() or None


@functools.cache
def code_digest() -> str:
    """A short hash of the project's code (the .py files of pipeline/ and stages/).

    A finished run is reused only for the same config *and* this digest: after a change to the
    code, the same config is a different experiment.
    """
    digest = hashlib.sha256()
    for path in sorted(p for folder in ("pipeline", "stages")
                       for p in (PROJECT_ROOT / folder).rglob("*.py")):
        digest.update(path.relative_to(PROJECT_ROOT).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def _positive(name: str, value: float) -> None:
    """Reject a value that must be strictly positive."""
    if not value > 0:
        raise InputError(f"config {name} = {value!r}: expected a value > 0")


def _non_negative(name: str, value: float) -> None:
    """Reject a value that must be zero or positive."""
    if not value >= 0:
        raise InputError(f"config {name} = {value!r}: expected a value >= 0")


# Fields where +inf means something: an LWR input left out of the model.
INFINITY_ALLOWED = ("model.lwr.bandwidths", "model.lwr.search.multipliers")


def _finite(name: str, value: Any) -> None:
    """Reject NaN or an infinite number anywhere in a (nested) config value (see above)."""
    if isinstance(value, float) and value == math.inf and name.startswith(INFINITY_ALLOWED):
        return
    if isinstance(value, dict):
        for key, item in value.items():
            _finite(f"{name}.{key}" if name else str(key), item)
    elif isinstance(value, list):
        for index, item in enumerate(value):
            _finite(f"{name}[{index}]", item)
    elif isinstance(value, float) and not math.isfinite(value):
        raise InputError(f"config {name} = {value!r}: expected a finite number")


def _at_least(name: str, value: int, minimum: int) -> None:
    """Reject an integer below a minimum (a count, a number of frames or iterations)."""
    if value < minimum:
        raise InputError(f"config {name} = {value!r}: expected an integer >= {minimum}")


def _one_of(name: str, value: str, options: tuple[str, ...]) -> None:
    """Reject a value outside a fixed set of options."""
    if value not in options:
        raise InputError(f"config {name} = {value!r}: expected one of {', '.join(options)}")


@dataclass
class DemonstratorConfig:
    pumps: int = 1
    length_m: float = 0.18
    hand_range_m: float = 0.4
    balance_after_s: float = 2.0
    balance_data_s: float = 30.0
    balance_length_m: float | None = None  # null: the robot's pendulum
    balance_push_rad_s: float = 0.3
    balance_hand_noise_m_s2: float = 6.0
    angle_noise_rad: float = 0.01
    position_noise_m: float = 0.003
    pump_accel_m_s2: float | None = None

    def __post_init__(self) -> None:
        if self.pumps not in (1, 2):
            raise InputError(f"config demo.demonstrator.pumps = {self.pumps!r}: expected 1 or 2")
        for name in ("length_m", "hand_range_m", "balance_data_s"):
            _positive(f"demo.demonstrator.{name}", getattr(self, name))
        if self.balance_length_m is not None:
            _positive("demo.demonstrator.balance_length_m", self.balance_length_m)
        for name in ("balance_after_s", "balance_push_rad_s", "balance_hand_noise_m_s2",
                     "angle_noise_rad", "position_noise_m"):
            _non_negative(f"demo.demonstrator.{name}", getattr(self, name))
        if self.pump_accel_m_s2 is not None:
            _positive("demo.demonstrator.pump_accel_m_s2", self.pump_accel_m_s2)


@dataclass
class DemoConfig:
    name: str = "one_pump"
    path: str | None = None
    balance_path: str | None = None
    length_m: float | None = None  # the swing-up's pendulum; null: the demonstrator's
    rescale: bool = False  # Froude-rescale the swing-up to another pendulum (§7)
    rescale_to_m: float | None = None  # that pendulum's length; null: the robot's
    demonstrator: DemonstratorConfig = field(default_factory=DemonstratorConfig)

    def __post_init__(self) -> None:
        for name in ("length_m", "rescale_to_m"):
            if getattr(self, name) is not None:
                _positive(f"demo.{name}", getattr(self, name))
        if self.rescale and self.path and self.length_m is None:
            raise InputError("config demo.length_m = None: expected the length [m] of the "
                             "pendulum in demo.path to rescale its swing-up (demo.rescale)")

    def pendulum_length(self) -> float:
        """The length of the demonstrated swing-up's pendulum (Eq. 1's l of its dynamics)."""
        return self.demonstrator.length_m if self.length_m is None else self.length_m


@dataclass
class BandwidthSearchConfig:
    multipliers: list[float] = field(
        default_factory=lambda: [0.25, 0.5, 1.0, 2.0, 4.0, float("inf")])
    folds: int = 5
    sweeps: int = 2
    split: str = "trials"
    rule: str = "one_standard_error"


@dataclass
class LwrConfig:
    inputs: list[str] = field(default_factory=lambda: list(LWR_INPUTS))
    bandwidths: list[float] | None = None
    oversmoothing: float = 2.0
    ridge: float = 1.0e-5
    cutoff: float = 4.0
    local_form: str = "control_affine"
    required: list[str] = field(default_factory=lambda: ["u"])
    search: BandwidthSearchConfig = field(default_factory=BandwidthSearchConfig)

    def __post_init__(self) -> None:
        for name in self.inputs:
            _one_of("model.lwr.inputs", name, LWR_INPUTS)
        for name in self.required:
            _one_of("model.lwr.required", name, tuple(self.inputs))
        _one_of("model.lwr.local_form", self.local_form, ("control_affine", "linear"))
        if self.required and not any(math.isfinite(m) for m in self.search.multipliers):
            raise InputError("config model.lwr.search.multipliers are all inf: expected a "
                             "finite one for the required inputs (model.lwr.required)")
        if self.bandwidths is not None:
            if len(self.bandwidths) != 5:
                raise InputError(f"config model.lwr.bandwidths has {len(self.bandwidths)} "
                                 "entries: expected 5 (theta, theta_dot, x, x_dot, u)")
            for i, value in enumerate(self.bandwidths):
                _positive(f"model.lwr.bandwidths[{i}]", value)
        _positive("model.lwr.oversmoothing", self.oversmoothing)
        _positive("model.lwr.ridge", self.ridge)
        _positive("model.lwr.cutoff", self.cutoff)
        if not self.search.multipliers:
            raise InputError("config model.lwr.search.multipliers is empty: expected values > 0")
        for i, value in enumerate(self.search.multipliers):
            _positive(f"model.lwr.search.multipliers[{i}]", value)
        _at_least("model.lwr.search.folds", self.search.folds, 2)
        _one_of("model.lwr.search.split", self.search.split, ("contiguous", "shuffled", "trials"))
        _one_of("model.lwr.search.rule", self.search.rule, ("one_standard_error", "best"))
        _at_least("model.lwr.search.sweeps", self.search.sweeps, 1)


@dataclass
class ModelConfig:
    kind: str = "parametric"
    angle_at: str = "mid_frame"  # Eq. 1 (parametric)
    window_frames: int = 6  # Eq. 1 (parametric)
    trial_smoothing: float = 1.0e-6  # smoothing-spline penalty for the robot trials' states
    after_plan_s: float = 0.0  # free swing after the plan kept as training data
    hand_from: str = "auto"  # the model's u: commanded, the encoders' (through a servo), auto
    auto_residual_ratio: float = 2.0  # hand_from = auto: encoders beyond this residual ratio
    lwr: LwrConfig = field(default_factory=LwrConfig)  # nonparametric

    def __post_init__(self) -> None:
        _at_least("model.window_frames", self.window_frames, 1)
        _one_of("model.kind", self.kind, ("parametric", "nonparametric"))
        _one_of("model.angle_at", self.angle_at, ("mid_frame", "frame_start"))
        _one_of("model.hand_from", self.hand_from, ("commands", "encoders", "auto"))
        if not self.auto_residual_ratio >= 1.0:
            raise InputError(f"config model.auto_residual_ratio = {self.auto_residual_ratio!r}: "
                             "expected a number >= 1 (the residual ratio beyond which the "
                             "encoders explain Eq. 1 better)")
        _positive("model.trial_smoothing", self.trial_smoothing)
        _non_negative("model.after_plan_s", self.after_plan_s)


@dataclass
class StateWeights:
    theta: float = 1.0
    theta_dot: float = 1.0
    x: float = 1.0
    x_dot: float = 1.0

    def as_list(self) -> list[float]:
        """The weights in state order (theta, theta_dot, x, x_dot)."""
        return [self.theta, self.theta_dot, self.x, self.x_dot]


@dataclass
class SupportConfig:
    weight: float = 0.0
    min_relative: float = 0.5


@dataclass
class PlannerConfig:
    knot_spacing_frames: int = 6
    weights: StateWeights = field(default_factory=StateWeights)
    control_weight: float = 0.0005
    transition_weights: StateWeights = field(default_factory=StateWeights)
    workspace_margin_m: float = 0.05
    workspace_weight: float = 1.0e4
    braking_fraction: float = 0.5
    catch_horizon_s: float = 3.0
    max_iterations: int = 200
    support: SupportConfig = field(default_factory=SupportConfig)
    step_weight: float = 0.0

    def __post_init__(self) -> None:
        _at_least("planner.knot_spacing_frames", self.knot_spacing_frames, 1)
        for group in ("weights", "transition_weights"):
            for name, value in asdict(getattr(self, group)).items():
                _non_negative(f"planner.{group}.{name}", value)
        _non_negative("planner.control_weight", self.control_weight)
        _non_negative("planner.workspace_margin_m", self.workspace_margin_m)
        _non_negative("planner.workspace_weight", self.workspace_weight)
        if not 0 < self.braking_fraction <= 1:
            raise InputError(f"config planner.braking_fraction = {self.braking_fraction!r}: "
                             "expected a value in (0, 1]")
        _non_negative("planner.catch_horizon_s", self.catch_horizon_s)
        _non_negative("planner.support.weight", self.support.weight)
        _non_negative("planner.step_weight", self.step_weight)
        _positive("planner.support.min_relative", self.support.min_relative)
        _at_least("planner.max_iterations", self.max_iterations, 1)


@dataclass
class StallConfig:
    min_height_gain: float = 0.02
    min_parameter_change: float = 0.01
    min_plan_change: float = 0.02


@dataclass
class SearchConfig:
    initial: float = 0.5
    step: float = 0.2


ADJUST_STRATEGIES = ("none", *TASK_PARAMETERS, "auto")


def _search_start(name: str, parameter: str, initial: float, step: float) -> None:
    """Reject a search on `parameter` that cannot start: negative values, or c's floor."""
    _non_negative(f"{name}.initial", initial)
    _non_negative(f"{name}.step", step)
    if parameter == "c" and not initial < -SLOWEST_C:
        # The search starts at -initial after an overshoot; the pace 1 + c t / T needs c > -1/2.
        raise InputError(f"config {name}.initial = {initial!r}: expected a value below "
                         f"{-SLOWEST_C:g} for c")


@dataclass
class AdjustConfig:
    strategy: str = "delta_theta"
    initial: float = 0.5
    step: float = 0.2
    candidates: dict[str, SearchConfig] = field(default_factory=dict)  # adjust=auto's
    stall: StallConfig = field(default_factory=StallConfig)

    def __post_init__(self) -> None:
        _one_of("adjust.strategy", self.strategy, ADJUST_STRATEGIES)
        _search_start("adjust", self.strategy, self.initial, self.step)
        if self.strategy == "auto" and not self.candidates:
            raise InputError("config adjust.candidates is empty: adjust=auto expected task "
                             f"parameters to choose from ({', '.join(TASK_PARAMETERS)})")
        if self.strategy != "auto" and self.candidates:
            raise InputError(f"config adjust.candidates: only adjust.strategy=auto chooses among "
                             f"candidates, not {self.strategy}")
        for parameter, search in self.candidates.items():
            _one_of("adjust.candidates", parameter, TASK_PARAMETERS)
            _search_start(f"adjust.candidates.{parameter}", parameter, search.initial,
                          search.step)
        _non_negative("adjust.stall.min_height_gain", self.stall.min_height_gain)
        _non_negative("adjust.stall.min_parameter_change", self.stall.min_parameter_change)
        _non_negative("adjust.stall.min_plan_change", self.stall.min_plan_change)


@dataclass
class TrackingConfig:
    enabled: bool = True
    uri: str | None = None
    experiment: str = "swingup"
    rerun: bool = True
    skip_finished: bool = True

    def __post_init__(self) -> None:
        if self.uri is not None and "://" not in self.uri:
            raise InputError(f"config tracking.uri = {self.uri!r}: expected a URI such as "
                             "http://127.0.0.1:5000 or sqlite:///path/to/mlflow.db")


@dataclass
class TrialsConfig:
    max: int = 8

    def __post_init__(self) -> None:
        _at_least("trials.max", self.max, 1)


@dataclass
class CaptureConfig:
    angle_rad: float = 0.5
    velocity_rad_s: float = 3.0

    def __post_init__(self) -> None:
        _positive("capture.angle_rad", self.angle_rad)
        _positive("capture.velocity_rad_s", self.velocity_rad_s)


@dataclass
class BalanceConfig:
    q: list[float] = field(default_factory=lambda: [1200.0, 25.0, 125.0, 50.0])
    r: float = 1.5
    servo_model: bool = True  # design Eq. 5 for the servo identified on the trials so far

    def __post_init__(self) -> None:
        if len(self.q) != 4:
            raise InputError(f"config balance.q has {len(self.q)} entries: expected 4")
        for i, value in enumerate(self.q):
            _non_negative(f"balance.q[{i}]", value)
        _positive("balance.r", self.r)


@dataclass
class SmoothingConfig:
    swing: float = 1.0e-5
    balance: float = 1.0e-3

    def __post_init__(self) -> None:
        _positive("smoothing.swing", self.swing)
        _positive("smoothing.balance", self.balance)


@dataclass
class SuccessConfig:
    hold_s: float = 5.0
    angle_rad: float = 0.35

    def __post_init__(self) -> None:
        _positive("success.hold_s", self.hold_s)
        _positive("success.angle_rad", self.angle_rad)


@dataclass
class Config:
    """The whole experiment (the composed `conf/config.yaml`)."""

    seed: int = 0
    robot: RobotSettings = MISSING
    demo: DemoConfig = field(default_factory=DemoConfig)
    model: ModelConfig = field(default_factory=ModelConfig)
    planner: PlannerConfig = field(default_factory=PlannerConfig)
    adjust: AdjustConfig = field(default_factory=AdjustConfig)
    tracking: TrackingConfig = field(default_factory=TrackingConfig)
    trials: TrialsConfig = field(default_factory=TrialsConfig)
    capture: CaptureConfig = field(default_factory=CaptureConfig)
    balance: BalanceConfig = field(default_factory=BalanceConfig)
    smoothing: SmoothingConfig = field(default_factory=SmoothingConfig)
    success: SuccessConfig = field(default_factory=SuccessConfig)

    def __post_init__(self) -> None:
        _at_least("seed", self.seed, 0)

    def as_dict(self) -> dict[str, Any]:
        """The config as plain nested dicts (what summary.json and MLflow params carry)."""
        return asdict(self)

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

    length_scale: list[float] = field(default_factory=lambda: [0.8, 1.2])
    tip_mass_scale: list[float] = field(default_factory=lambda: [0.5, 1.5])
    friction_scale: list[float] = field(default_factory=lambda: [0.0, 3.0])
    servo_lag_s: list[float] = field(default_factory=lambda: [0.01, 0.04])
    vision_delay_s: list[float] = field(default_factory=lambda: [0.08, 0.16])
    vision_noise_scale: list[float] = field(default_factory=lambda: [0.5, 2.0])

    def __post_init__(self) -> None:
        for name in ("length_scale", "vision_noise_scale"):
            _range(f"ranges.{name}", getattr(self, name), positive=True)
        for name in ("tip_mass_scale", "friction_scale", "servo_lag_s", "vision_delay_s"):
            _range(f"ranges.{name}", getattr(self, name), positive=False)

    def as_items(self) -> list[tuple[str, list[float]]]:
        """(name, [low, high]) of every range, in the order plants draw them."""
        return [(name, getattr(self, name)) for name in (
            "length_scale", "tip_mass_scale", "friction_scale", "servo_lag_s", "vision_delay_s",
            "vision_noise_scale")]


def _range(name: str, bounds: list[float], positive: bool) -> None:
    """Reject a range that is not [low, high] with low <= high, in the values allowed."""
    if len(bounds) != 2:
        raise InputError(f"config {name} = {bounds!r}: expected [low, high]")
    low, high = bounds
    if not low <= high:
        raise InputError(f"config {name} = {bounds!r}: expected low <= high (an inverted range)")
    (_positive if positive else _non_negative)(f"{name}[0]", low)


@dataclass
class CemConfig:
    """The model-free baseline: the cross-entropy method on the planner's spline knots."""

    population: int = 4  # candidates (real trials) per generation
    elites: int = 2  # the best of a generation, whose mean is the next mean
    sigma_m_s2: float = 3.0  # initial standard deviation of every knot
    std_smoothing: float = 0.5  # weight of the elites' spread in the next spread

    def check(self, name: str) -> None:
        """Validate the population and elite sizes under `name` (cem or large)."""
        _at_least(f"{name}.population", self.population, 2)
        _at_least(f"{name}.elites", self.elites, 1)
        if self.elites >= self.population:
            raise InputError(f"config {name}.elites = {self.elites!r}: expected fewer than "
                             f"{name}.population ({self.population})")

    def __post_init__(self) -> None:
        self.check("cem")
        _positive("cem.sigma_m_s2", self.sigma_m_s2)
        if not 0 < self.std_smoothing <= 1:
            raise InputError(f"config cem.std_smoothing = {self.std_smoothing!r}: expected a "
                             "value in (0, 1]")


@dataclass
class LargeBudgetConfig:
    """The cross-entropy method again with a larger budget, on the first `plants` plants (all
    of them if the study has fewer)."""

    plants: int = 10
    trials: int = 100
    population: int = 10
    elites: int = 3

    def __post_init__(self) -> None:
        _at_least("large.plants", self.plants, 0)
        _at_least("large.trials", self.trials, 1)
        CemConfig(self.population, self.elites).check("large")


@dataclass
class RobustnessConfig:
    """The robustness study over drawn plants (the composed conf/robustness.yaml)."""

    plants: int = 50
    seed: int = 0
    n_jobs: int = -1
    trials: int = 8
    ranges: PlantRanges = field(default_factory=PlantRanges)
    learners: dict[str, list[str]] = field(default_factory=lambda: {"default": []})
    cem: CemConfig = field(default_factory=CemConfig)
    large: LargeBudgetConfig = field(default_factory=LargeBudgetConfig)

    def __post_init__(self) -> None:
        _at_least("plants", self.plants, 1)
        _at_least("seed", self.seed, 0)
        _at_least("trials", self.trials, 1)
        if self.n_jobs == 0 or self.n_jobs < -1:
            raise InputError(f"config n_jobs = {self.n_jobs!r}: expected -1 (all cores) or a "
                             "count >= 1")
        if not self.learners:
            raise InputError("config learners is empty: expected at least one learner "
                             "configuration (name: [overrides])")

    def as_dict(self) -> dict[str, Any]:
        """The study's config as plain nested dicts (what robustness.json carries)."""
        return asdict(self)


def compose_robustness(overrides: list[str] | None = None) -> RobustnessConfig:
    """Compose conf/robustness.yaml with Hydra overrides and validate it."""
    return validate(_hydra_compose("robustness", overrides), RobustnessConfig)


def job_name(config: dict[str, Any]) -> str:
    """A job's name from its choices, e.g. parametric-one_pump-delta_theta-default-seed0.

    Takes the plain config (as summary.json carries it), so readers of finished jobs share it.
    """
    parts = [config["model"]["kind"], config["demo"]["name"], config["adjust"]["strategy"],
             config["robot"]["name"]]
    return "-".join(str(p) for p in parts) + f"-seed{config['seed']}"


def validate(raw: Any, schema: type = Config, node: str = "") -> Any:
    """Validate a composed config (DictConfig or plain dict) against the schema (a dataclass);
    `node` is where it sits in the whole config (e.g. "tracking"), for the error's key."""
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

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
    _finite(node, asdict(config))
    return config


def load_params(path: Path | str) -> Config:
    """Load and validate a composed config file such as `params.yaml`."""
    import yaml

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
    return validate(_hydra_compose("config", overrides))


def _hydra_compose(name: str, overrides: list[str] | None) -> Any:
    """The config `name` of `conf/` composed by Hydra with the overrides (unvalidated)."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    try:
        with initialize_config_dir(str(PROJECT_ROOT / "conf"), version_base="1.3"):
            return hydra_compose(name, overrides=overrides or [])
    except (HydraException, OmegaConfBaseException) as error:
        raise InputError(f"config: {str(error).splitlines()[0]}") from None
