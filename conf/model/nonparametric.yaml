# §4 nonparametric model: locally weighted regression (local linear fits, Gaussian weights,
# ridge on the slopes; options in lwr/default.yaml, e.g. model.lwr.oversmoothing=3) on the
# database of all robot trials so far, predicting theta_dot[k+1] from
# (theta, theta_dot, x, x_dot, x_ddot) with no knowledge of Eq. 1.
defaults:
  - lwr: default
  - _self_

kind: nonparametric
# Smoothing penalty (scipy make_smoothing_spline `lam`) for the robot trials' states. LWR is
# fitted to one-step changes of theta_dot, which the parametric model's lighter smoothing leaves
# noisy; at this penalty Eq. 1 explains them as well as it does the true states' (no bias yet).
trial_smoothing: 1.0e-5
# Seconds of the free swing after the plan (no balance controller) also kept as training data.
after_plan_s: 0.0
# Eq. 1 options, unused by this model (every model config has the same keys for DVC's params).
angle_at: mid_frame
window_frames: 6
# The model's u: commands, the commanded hand acceleration, as in the paper (the model absorbs
# the servo's tracking errors); encoders, the hand's own acceleration from its joint sensors,
# the plan then driving the hand through the servo identified on the trials
# (`stages.fit.fit_servo`, `stages.plan.hand_motion`); auto (beyond the paper, the default),
# chosen on the first trial: the commands unless Eq. 1 fitted with them leaves more than
# auto_residual_ratio times the residual it leaves fitted with the encoders'
# (`stages.fit.hand_source`). The ratio stays near 1 where the hand follows its commands and
# is large where a servo lag leaves Eq. 1 on the commands undershooting every plan; 2 lies
# between. Not encoders always: on the paper's robot the accurate plans then arrive with the
# demonstrated transition's speed, which the catch does not absorb (docs/robustness.md).
hand_from: auto
auto_residual_ratio: 2.0
