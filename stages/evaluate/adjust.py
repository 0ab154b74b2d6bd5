"""What direct task-level learning adjusts and how (conf/adjust), and adjust=auto's choice."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field


@dataclass(frozen=True)
class SearchSettings:
    """Where the binary search on one task parameter starts (+-initial) and its first step."""

    initial: float
    step: float


@dataclass(frozen=True)
class AdjustSettings:
    """The direct task-level learning strategy (conf/adjust).

    `strategy` is none, auto or the LearnerState field searched (one of TASK_PARAMETERS);
    `candidates` are auto's parameters with their searches (whose first move is also what
    `stages.evaluate.choice` measures the effect of).
    """

    strategy: str
    initial: float
    step: float
    min_height_gain: float
    min_parameter_change: float
    min_plan_change: float
    candidates: dict[str, SearchSettings]

    def search(self, name: str) -> SearchSettings:
        """The search settings of task parameter `name`."""
        if self.strategy == "auto":
            return self.candidates[name]
        return SearchSettings(self.initial, self.step)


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
