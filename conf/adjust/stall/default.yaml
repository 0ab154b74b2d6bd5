# When model-based learning counts as stalled (§6.3), for every adjust strategy: the highest
# point did not improve by min_height_gain over the previous trial, or the model stopped
# changing (relative change of every parameter below min_parameter_change), or the plan stopped
# changing (relative RMS change of the planned hand acceleration below min_plan_change: the
# paper's nonparametric stall, "the new data does not result in a changed planned trajectory").
min_height_gain: 0.02  # of the height fraction (0 hanging, 1 upright)
min_parameter_change: 0.01
min_plan_change: 0.02
