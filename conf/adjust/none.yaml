# Pure model-based learning: the baseline the paper compares direct task-level learning with.
strategy: none
initial: 0.0
step: 0.0
stall:
  min_height_gain: 0.02
  min_parameter_change: 0.01
  # ... or the plan stopped changing (relative RMS change of the planned hand acceleration
  # below this: the paper's nonparametric stall, "the new data does not result in a changed
  # planned trajectory").
  min_plan_change: 0.02
