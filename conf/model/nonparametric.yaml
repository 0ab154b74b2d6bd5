# §4 nonparametric model: locally weighted regression (local linear fits, Gaussian weights,
# ridge on the slopes; options in lwr/default.yaml, e.g. model.lwr.oversmoothing=3) on the
# database of all robot trials so far, predicting theta_dot[k+1] from
# (theta, theta_dot, x, x_dot, x_ddot) with no knowledge of Eq. 1.
defaults:
  - lwr: default
  - _self_

kind: nonparametric
# Smoothing penalty for the robot trials' states. LWR is fitted to one-step changes of
# theta_dot, which the light smoothing of the parametric model leaves noisy: on a trial-1
# recording, Eq. 1 explains the one-step changes to an RMSE of 0.40 rad/s at 1e-6, 0.14 at
# 1e-5 (0.14 on the true states too).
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
# (`stages.fit.hand_source`). Measured on trial 1: 0.89-1.36 on the paper's robot (seeds 0-9),
# 3.1-8.7 on drawn plants whose servo lag (0.038-0.040 s) left Eq. 1 on the commands
# undershooting every plan. Encoders throughout make the paper's robot worse: its accurate
# plans arrive with the demonstrated transition's speed, which the catch does not absorb
# (default job, seeds 0-9: 4 2 3 2 2 4 4 2 4 4 instead of 2 on every seed; README).
hand_from: auto
auto_residual_ratio: 2.0
