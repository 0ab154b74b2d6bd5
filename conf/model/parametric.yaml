defaults:
  - lwr: default  # unused by this model (every model config has the same keys for DVC)
  - _self_

# Eq. 1 fitted by linear regression on the swing-up segments of all robot trials so far.
kind: parametric
# Where in the 60 Hz frame Eq. 1's sin/cos terms take the angle: frame_start is the paper's
# literal theta_k; mid_frame (theta_k + dt theta_dot_k / 2) removes a discretisation bias
# that the fast upswing puts into a2 and the planner turns into overshoot.
angle_at: mid_frame
# Eq. 1 is regressed on sums over this many consecutive frames, so that its regressors come
# from angles and exact commands instead of noisy estimated velocities (1 = one-step form).
window_frames: 6
# The robot trials' states come from smoothing splines with this penalty (scipy
# make_smoothing_spline `lam`): heavier smoothing shrinks the accelerations and biases a2
# low, and even a slightly low a2 makes plans overshoot. The window sums average the noise
# this light smoothing leaves. (white_jerk: see conf/model/nonparametric.yaml.)
trial_smoother: spline
trial_smoothing: 1.0e-6
trial_jerk_psd: [1000.0, 1.0e4]  # white_jerk only
# Seconds of the free swing after the plan (no balance controller) also kept as training data.
after_plan_s: 0.0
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
