"""Stage `plan`: trajectory optimisation of the hand motion on the learned model (§6.1).

The hand acceleration is a cubic spline through knots (scipy); the cost is Eq. 6, the
deviation of a rollout of the learned model from the (adjusted) demonstration plus effort; the
knots start from the demonstrated hand motion and are adjusted by a gradient-based least-squares
method (scipy.optimize.least_squares, trust-region Gauss-Newton/Levenberg-Marquardt) with the
exact Jacobian from forward sensitivities through the rollout, the system compressed to one row
per knot (plus one) first. Trial 1 imitates instead.
"""

from stages.plan.hand import hand_motion
from stages.plan.knots import knot_basis, target_knots
from stages.plan.predictors import (
    StepPrediction,
    ThetaDotModel,
    eq1_theta_dot,
    lwr_theta_dot,
    theta_dot_model,
)
from stages.plan.problem import PlanProblem, plan_problem
from stages.plan.rollout import Rollout, hand_sensitivities, rollout, sensitivities
from stages.plan.settings import PlannerSettings
from stages.plan.solver import compressed, optimise_knots
from stages.plan.support import DataSupport, support_residuals
from stages.plan.swing_up import catch_exceeded, imitation_plan, plan_swing_up
from stages.plan.target import adjusted_target, final_swing_start, paced_swing
from stages.plan.workspace import stopping_point

__all__ = [
    "DataSupport", "PlanProblem", "PlannerSettings", "Rollout", "StepPrediction",
    "ThetaDotModel", "adjusted_target", "catch_exceeded", "compressed", "eq1_theta_dot",
    "final_swing_start", "hand_motion", "hand_sensitivities", "imitation_plan", "knot_basis",
    "lwr_theta_dot", "optimise_knots", "paced_swing", "plan_problem", "plan_swing_up",
    "rollout", "sensitivities", "stopping_point", "support_residuals", "target_knots",
    "theta_dot_model",
]
