# §6.3 direct task-level learning, "schemes which adjust the desired terminal velocity": when
# model-based learning stops making progress, a binary search on the shift of the desired
# pendulum angular velocity at the planned transition, ramped in over the final swing as
# delta_theta's angle shift is, positive along the swing (more energy).
strategy: terminal_velocity
# Measured on the drag robot's two-pump stall (parametric model, seeds 0-9, trials to success):
# starting at 1, 2, 3, 4, 5 rad/s (step half of it) gave 7-8, 5, 4, 6 (seed 0: 4) and 5-7:
# about 2.5-3.5 rad/s succeeds (2.5 for some seeds), 4 overshoots for 9 of 10. In the plan, on
# the learned model, 1 rad/s adds about 3 (rad/s)^2 of energy at the transition and delta_theta's
# 0.5 rad about 6.5, so 3 rad/s is a somewhat larger first move than delta_theta's.
initial: 3.0  # rad/s
# About the width of that window: from a near miss the first step lands within reach of it
# (and on the drag robot's 4 rad/s, the overshoot the bisection needs).
step: 1.0  # rad/s, halved each time the outcome flips between undershoot and overshoot
candidates: {}  # only adjust=auto chooses among candidates
