"""The planner's weights and limits (conf/planner)."""

from __future__ import annotations

from dataclasses import dataclass

from stages.plan.support import DataSupport
from stages.task import Eq6Weights


@dataclass(frozen=True)
class PlannerSettings:
    """Weights and limits of the optimisation (see conf/planner)."""

    knot_spacing_frames: int
    reward: Eq6Weights
    workspace_m: float
    workspace_margin_m: float
    workspace_weight: float
    accel_limit: float
    braking_accel: float
    max_iterations: int
    capture_angle: float
    capture_velocity: float
    support: DataSupport
    # Trust region on the step from the last executed hand motion: weight on (u - u_last)^2
    # per frame (0: off), so that the plan stays where the last trial gave the model data.
    step_weight: float
    # Where the balance controller's catch takes the hand handed over at the transition:
    # per frame of the catch, the hand's position for a unit hand offset and a unit hand
    # velocity (`stages.fit.catch_hand_response`); empty: not considered.
    catch_response: tuple[tuple[float, float], ...]

    @property
    def hand_limit(self) -> float:
        """How far out the plan keeps the hand, and the catch: the workspace less its margin."""
        return self.workspace_m - self.workspace_margin_m
