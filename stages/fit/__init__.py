"""Stage `fit`: learn the task model (§4) and the balance policy (§5).

Nonparametric (§4): locally weighted regression (`stages.fit.lwr`) predicting theta_dot[k+1]
from (theta, theta_dot, x, x_dot, x_ddot) without Eq. 1's structure, its bandwidths tuned by
cross-validation and then widened by the oversmoothing factor the planner needs (§7).
Parametric: Eq. 1,
    theta_dot[k+1] = (1 - a1) theta_dot[k] + a2 (sin theta[k] + u[k] cos theta[k] / g),
by linear regression on the swing-up segments of all robot trials so far, with the commanded
hand acceleration as u (so the model absorbs the robot's tracking errors, as the paper notes).
Balance: a local linear model of the Eq. 3 form fitted to balancing data; its LQR gain from
`control.dlqr` with the Eq. 4 weights gives the Eq. 5 policy.
"""

from stages.fit.balance import balance_gain, balance_system, catch_hand_response, fit_balance
from stages.fit.hand_source import HAND_SOURCES, hand_source
from stages.fit.nonparametric import (
    LWR_PERIODIC,
    LocalModelSettings,
    affine_input,
    fit_nonparametric,
    local_model,
    lwr_data,
)
from stages.fit.parametric import (
    eq1_regression_data,
    eq1_residual,
    fit_parametric,
    model_angle,
    window_sums,
)
from stages.fit.regression import linear_coefficients
from stages.fit.rows import (
    FRAME,
    ROW_COLUMNS,
    THETA_DOT_K,
    THETA_DOT_NEXT,
    THETA_K,
    THETA_NEXT,
    TRIAL,
    U_K,
    training_rows,
)
from stages.fit.servo import fit_servo, plannable_servo
from stages.fit.task_model import fit_task_model

__all__ = [
    "FRAME", "HAND_SOURCES", "LWR_PERIODIC", "LocalModelSettings", "ROW_COLUMNS",
    "THETA_DOT_K", "THETA_DOT_NEXT", "THETA_K", "THETA_NEXT", "TRIAL", "U_K", "affine_input",
    "balance_gain", "balance_system", "catch_hand_response", "eq1_regression_data",
    "eq1_residual", "fit_balance", "fit_nonparametric", "fit_parametric", "fit_servo",
    "fit_task_model", "hand_source", "linear_coefficients", "local_model", "lwr_data",
    "model_angle", "plannable_servo", "training_rows", "window_sums",
]
