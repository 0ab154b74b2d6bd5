# §6.3 direct task-level learning: when model-based learning stops making progress, a binary
# search on the shift of the desired pendulum angle at the planned transition.
strategy: delta_theta
initial: 0.5  # rad
step: 0.2  # rad, bisection: halved each time the outcome flips between undershoot and overshoot
min_step: 0.1  # rad, secant: the smallest move (initial is the largest)
slope: 0.3  # per rad, secant: the realised arrival energy's change it assumes at first
candidates: {}  # only adjust=auto chooses among candidates
