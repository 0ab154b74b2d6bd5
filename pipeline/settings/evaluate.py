"""The settings of the evaluate stage: the success criterion, direct task-level learning."""

from __future__ import annotations

from pipeline.config import Config, plain
from pipeline.settings.task import reward
from stages.evaluate.adjust import AdjustSettings, SearchSettings
from stages.evaluate.evaluation import EvaluationSettings


def evaluation(config: Config) -> EvaluationSettings:
    """The success criterion and the Eq. 6 weights of the reported cost."""
    return EvaluationSettings(
        hold_s=config.success.hold_s, success_angle=config.success.angle_rad,
        capture_angle=config.capture.angle_rad, reward=reward(config),
    )


def adjust(config: Config) -> AdjustSettings:
    """The direct task-level learning settings."""
    a = config.adjust
    return AdjustSettings(
        strategy=plain(a.strategy), initial=a.initial, step=a.step, min_step=a.min_step,
        slope=a.slope, update=plain(a.update), tolerance=a.tolerance,
        min_height_gain=a.stall.min_height_gain,
        min_parameter_change=a.stall.min_parameter_change,
        min_plan_change=a.stall.min_plan_change,
        candidates={plain(name): SearchSettings(c.initial, c.step, c.min_step, c.slope)
                    for name, c in a.candidates.items()})
