"""What direct task-level learning adjusts and how (conf/adjust), and adjust=auto's choice."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field


@dataclass(frozen=True)
class SearchSettings:
    """One task parameter's search: bisection's first value (+-initial) and step; the
    secant's largest (initial) and smallest (min_step) move per trial, and the slope it
    assumes until two trials measure one (realised arrival energy per unit of the value)."""

    initial: float
    step: float
    min_step: float
    slope: float


@dataclass(frozen=True)
class AdjustSettings:
    """The direct task-level learning strategy (conf/adjust).

    `strategy` is none, auto or the LearnerState field searched (one of TASK_PARAMETERS);
    `candidates` are auto's parameters with their searches (whose first move is also what
    `stages.evaluate.choice` measures the effect of). `update` is how a running search moves
    (`stages.evaluate.updates`: "bisection" or "secant"); `tolerance` the arrival-energy miss
    below which the secant moves by its smallest step.
    """

    strategy: str
    initial: float
    step: float
    min_step: float
    slope: float
    update: str
    tolerance: float
    min_height_gain: float
    min_parameter_change: float
    min_plan_change: float
    candidates: dict[str, SearchSettings]

    def search(self, name: str) -> SearchSettings:
        """The search settings of task parameter `name`."""
        if self.strategy == "auto":
            return self.candidates[name]
        return SearchSettings(self.initial, self.step, self.min_step, self.slope)


@dataclass(frozen=True)
class ParameterChoice:
    """The task parameter `adjust=auto` searches, and why: a score per candidate (§7).

    `scores` are what the choice maximises; `details` the measurements behind them (per
    candidate, JSON-ready), kept in the learner history.
    """

    parameter: str
    scores: dict[str, float]
    details: dict[str, dict[str, float]] = field(default_factory=dict)


# adjust=auto's choice, given the direction the energy must move (+1 more, -1 less); called
# only when a search starts, as it replans.
Chooser = Callable[[float], ParameterChoice]
