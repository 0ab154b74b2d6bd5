# §6.3 direct task-level learning: when model-based learning stops making progress, a binary
# search on the shift of the desired pendulum angle at the planned transition.
strategy: delta_theta
initial: 0.5  # rad
step: 0.2  # rad, halved each time the outcome flips between undershoot and overshoot
stall:
  # "no progress": the highest point did not improve by this much over the previous trial ...
  min_height_gain: 0.02
  # ... or the model stopped changing (relative change of every parameter below this).
  min_parameter_change: 0.01
  # ... or the plan stopped changing (relative RMS change of the planned hand acceleration
  # below this: the paper's nonparametric stall, "the new data does not result in a changed
  # planned trajectory").
  min_plan_change: 0.02
