"""The config: the typed schema of `conf/` and loading a composed config into it.

`experiment` is one experiment's schema, `robustness` the robustness study's, `relations` the
checks between fields, `composition` Hydra's composition and its errors, `loading` validation
and params.yaml. This module re-exports them.
"""

from pipeline.config.composition import (
    compose_raw,
    group_options,
    no_option,
    parse_overrides,
)
from pipeline.config.experiment import (
    AUTO_PUMPS,
    PUMPS,
    AdjustConfig,
    BalanceConfig,
    CaptureConfig,
    Config,
    DemoConfig,
    DemonstratorConfig,
    FeasibilityConfig,
    ModelConfig,
    PlannerConfig,
    StateWeights,
    TrackingConfig,
    job_name,
    plain,
)
from pipeline.config.loading import (
    compose,
    compose_robustness,
    load_params,
    validate,
)
from pipeline.config.robustness import PlantRanges, RobustnessConfig, StudyMode

__all__ = ["AUTO_PUMPS", "PUMPS", "AdjustConfig", "BalanceConfig", "CaptureConfig", "Config",
           "DemoConfig", "DemonstratorConfig", "FeasibilityConfig", "ModelConfig",
           "PlannerConfig", "PlantRanges", "RobustnessConfig", "StateWeights", "StudyMode",
           "TrackingConfig", "compose", "compose_raw", "compose_robustness", "group_options",
           "job_name", "load_params", "no_option", "parse_overrides", "plain", "validate"]
