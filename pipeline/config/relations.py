"""Relations between fields, which a field's own type and bound cannot say: each is one line
naming the field and what was expected."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict
from typing import Any

from pipeline.colors import parse_color
from pipeline.config.experiment import PUMPS, Config, DemoConfig, TrackingConfig, plain
from pipeline.config.robustness import RobustnessConfig, StudyMode
from stages.errors import InputError
from stages.options import (
    LwrInput,
    Strategy,
    TaskParameter,
)
from stages.vocabulary import SLOWEST_C


def _key(node: str, name: str) -> str:
    """A field's key in the whole config, for a schema validated at `node` ("" for the root)."""
    return f"{node}.{name}" if node else name


def refuse(name: str, value: Any, expected: str) -> None:
    """Raise the one-line error for a field."""
    raise InputError(f"config {name} = {value!r}: expected {expected}")


def _check_search(name: str, parameter: str, initial: float) -> None:
    """A search on c starts at -initial after an overshoot; the pace 1 + c t / T needs c > -1/2."""
    if parameter == TaskParameter.c and not initial < -SLOWEST_C:
        refuse(f"{name}.initial", initial, f"a value below {-SLOWEST_C:g} for c")


def _experiment_relations(config: Config, node: str = "") -> None:
    """Relations within one experiment's config (validated at `node`)."""
    robot, demo, lwr, adjust = config.robot, config.demo, config.model.lwr, config.adjust
    if robot.physics_hz % 60:
        refuse(_key(node, "robot.physics_hz"), robot.physics_hz, "a positive multiple of 60")
    # robot=mjcf's path is `???` in its YAML, but a MISSING value does not override the
    # default's null in Hydra's merge: the missing file shows as null hand limits.
    needs = [f"robot.hand.{name} = null (the model's own)"
             for name in ("workspace_m", "accel_limit_m_s2") if getattr(robot.hand, name) is None]
    if not robot.path and (robot.name == "mjcf" or needs):
        refuse(_key(node, "robot.path"), None,
                f"a MuJoCo MJCF file, which {'robot=mjcf' if robot.name == 'mjcf' else needs[0]}"
                f" needs: type robot.path=FILE")
    pumps = demo.demonstrator.pumps
    if pumps not in PUMPS or isinstance(pumps, bool | float):
        refuse(_key(node, "demo.demonstrator.pumps"), pumps,
                "1, 2 or auto (the fewest the robot allows)")
    if demo.rescale and (demo.path or demo.video.path) and demo.length_m is None:
        refuse(_key(node, "demo.length_m"), None, "the length [m] of the pendulum in demo.path or "
                "demo.video.path to rescale its swing-up (demo.rescale)")
    _video_relations(demo, node)
    if [name for name in lwr.required if name not in lwr.inputs]:
        refuse(_key(node, "model.lwr.required"), plain(lwr.required),
                f"inputs of model.lwr.inputs "
                f"({', '.join(plain(lwr.inputs))})")
    if not lwr.search.multipliers:
        refuse(_key(node, "model.lwr.search.multipliers"), [], "values > 0")
    if lwr.required and not any(math.isfinite(m) for m in lwr.search.multipliers):
        refuse(_key(node, "model.lwr.search.multipliers"), lwr.search.multipliers,
                "a finite one for the required inputs (model.lwr.required)")
    if lwr.bandwidths is not None and len(lwr.bandwidths) != len(LwrInput):
        refuse(_key(node, "model.lwr.bandwidths"), lwr.bandwidths,
                f"{len(LwrInput)} entries ({', '.join(LwrInput)})")
    if len(config.model.trial_jerk_psd) != 2:
        refuse(_key(node, "model.trial_jerk_psd"), config.model.trial_jerk_psd,
                "2 entries (theta, x)")
    kicks = robot.disturbance
    if len(kicks.kicks_rad_s) != len(kicks.times_s):
        refuse(_key(node, "robot.disturbance.kicks_rad_s"), kicks.kicks_rad_s,
                f"one kick per time of robot.disturbance.times_s ({len(kicks.times_s)})")
    if len(config.balance.q) != 4:
        refuse(_key(node, "balance.q"), config.balance.q, "4 entries (theta, theta_dot, x, x_dot)")
    if config.balance.hold is not None and len(config.balance.hold.q) != 4:
        refuse(_key(node, "balance.hold.q"), config.balance.hold.q,
               "4 entries (theta, theta_dot, x, x_dot)")
    _check_search(_key(node, "adjust"), adjust.strategy, adjust.initial)
    if adjust.strategy == Strategy.auto and not adjust.candidates:
        refuse(_key(node, "adjust.candidates"), {},
                "task parameters for adjust=auto to choose from "
                f"({', '.join(TaskParameter)})")
    if adjust.strategy != Strategy.auto and adjust.candidates:
        refuse(_key(node, "adjust.candidates"), plain(asdict(adjust)["candidates"]),
                f"none: only adjust.strategy=auto chooses among candidates, not {adjust.strategy}")
    for parameter, search in adjust.candidates.items():
        _check_search(_key(node, f"adjust.candidates.{parameter}"), parameter, search.initial)
    _tracking_relations(config.tracking, _key(node, "tracking"))


def _video_relations(demo: DemoConfig, node: str = "") -> None:
    """A video or a CSV swing-up, not both; marker colours in one of their two forms; a trim
    that keeps something."""
    video = demo.video
    if video.path and demo.path:
        refuse(_key(node, "demo.video.path"), video.path,
                f"null when demo.path is given ({demo.path}): "
                "one swing-up, from a CSV or a video")
    for name in ("hand_color", "tip_color"):
        if parse_color(getattr(video, name)) is None:
            refuse(_key(node, f"demo.video.{name}"), plain(getattr(video, name)),
                    "a colour '#rrggbb' or [r, g, b] with 0-255 integers")
    if video.start_s is not None and video.end_s is not None and video.end_s <= video.start_s:
        refuse(_key(node, "demo.video.end_s"), video.end_s, f"a time after demo.video.start_s "
                f"({video.start_s})")


def _tracking_relations(tracking: TrackingConfig, node: str = "") -> None:
    """A tracking URI names its scheme (the node validated at `node`)."""
    if tracking.uri is not None and "://" not in tracking.uri:
        refuse(_key(node, "uri"), tracking.uri,
                "a URI such as http://127.0.0.1:5000 or sqlite:///path/to/mlflow.db")


def _study_relations(study: RobustnessConfig, node: str = "") -> None:
    """Relations within the robustness study's config (validated at `node`)."""
    for name, bounds in study.ranges.as_items():
        if len(bounds) != 2 or not bounds[0] <= bounds[1]:
            refuse(_key(node, f"ranges.{name}"), bounds, "[low, high] with low <= high")
    for name, budget in (("cem", study.cem), ("large", study.large)):
        if budget.elites >= budget.population:
            refuse(_key(node, f"{name}.elites"), budget.elites,
                    f"fewer than {name}.population ({budget.population})")
    if study.n_jobs == 0 or study.n_jobs < -1:
        refuse(_key(node, "n_jobs"), study.n_jobs, "-1 (all cores) or a count >= 1")
    if not study.learners:
        refuse(_key(node, "learners"), {},
                "at least one learner configuration (name: [overrides])")
    if study.mode == StudyMode.sensitivity and not study.sensitivity.values.as_items():
        refuse(_key(node, "sensitivity.values"), {}, "values for at least one criterion")


# The relations of each schema a config is validated against (whole, or one node of it).
RELATIONS: dict[type, Callable[[Any, str], None]] = {
    Config: _experiment_relations, RobustnessConfig: _study_relations,
    TrackingConfig: _tracking_relations,
}

