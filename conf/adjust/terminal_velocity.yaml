# §6.3 direct task-level learning, "schemes which adjust the desired terminal velocity": when
# model-based learning stops making progress, a binary search on the shift of the desired
# pendulum angular velocity at the planned transition, ramped in over the final swing as
# delta_theta's angle shift is, positive along the swing (more energy).
strategy: terminal_velocity
# The first shift starts inside the narrow window of shifts that rescue the drag robot's
# two-pump stall: smaller starts spend trials creeping up on the energy, larger ones overshoot.
# In the plan it adds somewhat more energy at the transition than delta_theta's 0.5 rad does
# (docs/two-pump.md).
initial: 3.0  # rad/s
# About the width of that window: from a near miss the first step lands within reach of it,
# or gives the overshoot the bisection needs.
step: 1.0  # rad/s, bisection: halved each time the outcome flips between undershoot and overshoot
min_step: 0.5  # rad/s, secant: the smallest move (initial is the largest)
slope: 0.05  # per rad/s, secant: the realised arrival energy's change it assumes at first
candidates: {}  # only adjust=auto chooses among candidates
