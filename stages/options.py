"""The choices among the stages' behaviours, as Enums a config validates (`pipeline.config`).

Kept apart from the stages themselves so that validating a config imports none of them.
"""

from __future__ import annotations

from enum import StrEnum


class ModelKind(StrEnum):
    """The task model (§4): Eq. 1 by linear regression, or locally weighted regression."""

    parametric = "parametric"
    nonparametric = "nonparametric"


class AngleAt(StrEnum):
    """Where in a 60 Hz frame Eq. 1's angle terms are evaluated."""

    mid_frame = "mid_frame"
    frame_start = "frame_start"


class ModelHand(StrEnum):
    """The model's u: the commanded hand acceleration, the encoders', or chosen on trial 1."""

    commands = "commands"
    encoders = "encoders"
    auto = "auto"


class TrialSmoother(StrEnum):
    """How a robot trial's vision measurements are smoothed into training rows."""

    spline = "spline"
    white_jerk = "white_jerk"


class LocalForm(StrEnum):
    """The local model of locally weighted regression: affine in u, or linear in all inputs."""

    control_affine = "control_affine"
    linear = "linear"


class FoldSplit(StrEnum):
    """How the bandwidth search's cross-validation folds split the rows."""

    contiguous = "contiguous"
    shuffled = "shuffled"
    trials = "trials"


class BandwidthRule(StrEnum):
    """Which bandwidth the search keeps: the best score, or the largest within one SE of it."""

    one_standard_error = "one_standard_error"
    best = "best"


class LwrInput(StrEnum):
    """An input of the nonparametric model: a state component or the hand acceleration u."""

    theta = "theta"
    theta_dot = "theta_dot"
    x = "x"
    x_dot = "x_dot"
    u = "u"


class Strategy(StrEnum):
    """§6.3's direct task-level learning: none, one task parameter, or chosen automatically."""

    none = "none"
    delta_theta = "delta_theta"
    terminal_velocity = "terminal_velocity"
    c = "c"
    auto = "auto"


class TaskParameter(StrEnum):
    """A task parameter a search can move (adjust=auto's candidates)."""

    delta_theta = "delta_theta"
    terminal_velocity = "terminal_velocity"
    c = "c"


class SearchUpdate(StrEnum):
    """How a running task-level search moves (`stages.evaluate.updates`)."""

    secant = "secant"
    bisection = "bisection"


class ArrivalTarget(StrEnum):
    """Where the planned swing-up ends: the demonstrated transition, or the centre of the band
    of arrivals the robot's own catch takes (`stages.execute.catch_model`)."""

    demonstrated = "demonstrated"
    catchable = "catchable"


class ArrivalParameter(StrEnum):
    """The task parameter whose values the catchable band is looked for along."""

    c = "c"
    delta_theta = "delta_theta"
