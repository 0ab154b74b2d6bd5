"""The execute stage's settings."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ExecutionSettings:
    """How a trial runs: capture region (§5), length of the balancing phase."""

    capture_angle: float
    capture_velocity: float
    balance_s: float
