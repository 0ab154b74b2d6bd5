"""Names of `stages.plan`, loaded on first use (`lazy_loader`): see `__init__.py`."""

from .hand import hand_motion
from .knots import knot_basis, target_knots
from .predictors import (
    StepPrediction,
    ThetaDotModel,
    eq1_theta_dot,
    lwr_theta_dot,
    theta_dot_model,
)
from .problem import PlanProblem, plan_problem
from .rollout import Rollout, hand_sensitivities, rollout, sensitivities
from .settings import PlannerSettings
from .solver import compressed, optimise_knots
from .support import DataSupport, support_residuals
from .swing_up import catch_exceeded, imitation_plan, plan_swing_up
from .target import adjusted_target, final_swing_start, paced_swing
from .workspace import stopping_point

__all__ = [
    "DataSupport", "PlanProblem", "PlannerSettings", "Rollout", "StepPrediction",
    "ThetaDotModel", "adjusted_target", "catch_exceeded", "compressed", "eq1_theta_dot",
    "final_swing_start", "hand_motion", "hand_sensitivities", "imitation_plan", "knot_basis",
    "lwr_theta_dot", "optimise_knots", "paced_swing", "plan_problem", "plan_swing_up",
    "rollout", "sensitivities", "stopping_point", "support_residuals", "target_knots",
    "theta_dot_model",
]
