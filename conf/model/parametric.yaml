# Eq. 1 fitted by linear regression on the swing-up segments of all robot trials so far.
kind: parametric
# Where in the 60 Hz frame Eq. 1's sin/cos terms take the angle: frame_start is the paper's
# literal theta_k; mid_frame (theta_k + dt theta_dot_k / 2) removes a discretisation bias
# that the fast upswing (0.17 rad per frame) puts into a2 and the planner turns into overshoot.
angle_at: mid_frame
# Eq. 1 is regressed on sums over this many consecutive frames, so that its regressors come
# from angles and exact commands instead of noisy estimated velocities (1 = one-step form).
window_frames: 6
