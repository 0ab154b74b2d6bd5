"""The evaluate stage's choices: which task parameter direct task-level learning searches."""

from __future__ import annotations

from enum import StrEnum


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
