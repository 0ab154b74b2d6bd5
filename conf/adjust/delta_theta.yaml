# §6.3 direct task-level learning: when model-based learning stops making progress, a binary
# search on the shift of the desired pendulum angle at the planned transition.
strategy: delta_theta
initial: 0.5  # rad
step: 0.2  # rad, halved each time the outcome flips between undershoot and overshoot
candidates: {}  # only adjust=auto chooses among candidates
