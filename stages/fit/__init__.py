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
