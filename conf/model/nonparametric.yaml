# §4 nonparametric model: locally weighted regression (local linear fits, Gaussian weights,
# ridge on the slopes; options in lwr/default.yaml, e.g. model.lwr.oversmoothing=3) on the
# database of all robot trials so far, predicting theta_dot[k+1] from
# (theta, theta_dot, x, x_dot, x_ddot) with no knowledge of Eq. 1.
defaults:
  - lwr: default
  - _self_

kind: nonparametric
# How the robot trials' vision measurements become states (`stages.fit.TrialSmoothing`):
# white_jerk, a Rauch-Tung-Striebel smoother whose prior is a white jerk (filterpy); spline,
# smoothing splines with the penalty trial_smoothing (scipy make_smoothing_spline `lam`). LWR
# is fitted to one-step changes of theta_dot: a spline's penalty on the second derivative
# shrinks them, the model then underrates what the hand does and its plans overshoot; the
# jerk prior leaves them as measured (docs/models.md).
trial_smoother: white_jerk
trial_smoothing: 1.0e-5  # spline only
# white_jerk: the prior's jerk spectral density for theta [rad^2/s^5] and x [m^2/s^5], the
# larger the less smoothing (the camera's noise is robot.vision's).
trial_jerk_psd: [1000.0, 1.0e4]
# Seconds of the free swing after the plan (no balance controller) also kept as training data.
after_plan_s: 0.0
# Where in the 60 Hz frame the angle input is taken: mid_frame (theta_k + dt theta_dot_k / 2)
# or frame_start (the paper's theta_k), as for Eq. 1 (`stages.fit.lwr_data`).
angle_at: mid_frame
# Eq. 1's option, unused by this model (every model config has the same keys for DVC's params).
window_frames: 6
# The model's u: encoders (beyond the paper, the default), the hand's own acceleration from
# its joint sensors, the plan then driving the hand through the servo identified on the
# trials (`stages.fit.fit_servo`, `stages.plan.hand_motion`); commands, the commanded hand
# acceleration, as in the paper (the model absorbs the servo's tracking errors); auto, chosen
# on the first trial as for Eq. 1 (conf/model/parametric.yaml). A local model of (theta, u)
# has no state for the servo's lag, which delays the hand's effect on the commands by a few
# frames: fitted on the commands it mispredicts every plan that changes their timing, on the
# encoders it predicts what the hand does (docs/models.md).
hand_from: encoders
auto_residual_ratio: 2.0
