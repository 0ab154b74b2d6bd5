"""Names of `stages.evaluate`, loaded on first use (`lazy_loader`): see `__init__.py`."""

from .adjust import AdjustSettings, Chooser, ParameterChoice, SearchSettings
from .energy import energy_direction, excess_energy_at_switch
from .evaluation import (
    EvaluationSettings,
    balanced_at_end,
    balanced_seconds,
    evaluate_trial,
    went_over_the_top,
)
from .search import SEARCH_FLOOR, next_learner_state
from .stall import plan_change, stall_reasons

__all__ = [
    "AdjustSettings", "Chooser", "EvaluationSettings", "ParameterChoice", "SEARCH_FLOOR",
    "SearchSettings", "balanced_at_end", "balanced_seconds", "energy_direction", "evaluate_trial",
    "excess_energy_at_switch", "next_learner_state", "plan_change", "stall_reasons",
    "went_over_the_top",
]
