# Direct task-level learning that picks its task parameter (§7: "The task parameters to adjust
# can be found automatically by comparing the planned and actual trajectories"). When
# model-based learning stops making progress, the failed trial's plan is made again on the
# learned model with each candidate moved by its search's first value (see
# stages/evaluate/choice.py), and the binary search runs on the candidate whose predicted effect
# on the execution best cancels the executed trajectory's deviation from the plan. Each
# candidate searches as its own strategy does (conf/adjust/<name>.yaml).
strategy: auto
initial: 0.0  # not used: each candidate has its own search (below)
step: 0.0
min_step: 0.0
slope: 1.0
candidates:
  delta_theta: {initial: 0.5, step: 0.2, min_step: 0.1, slope: 0.3}  # rad
  terminal_velocity: {initial: 3.0, step: 1.0, min_step: 0.5, slope: 0.05}  # rad/s
  c: {initial: 0.3, step: 0.15, min_step: 0.05, slope: 1.0}
