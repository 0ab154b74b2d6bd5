"""Stage `evaluate`: judge a trial and decide the next task-level adjustment (§6.2, §6.3).

Success is the pendulum staying near upright for several seconds with the hand inside the
workspace. When model-based learning stops making progress (the highest point stops rising,
the model parameters stop changing as in the paper's Table 1, or the plan stops changing as in
its nonparametric runs), direct task-level learning searches a task parameter by binary
search, its direction set by undershoot vs overshoot (for a lost catch, by the energy the
pendulum arrived with: `energy_direction`): the shift of the desired angle at the
planned transition (from 0.5 rad with an initial step of 0.2 rad), the shift of the desired
angular velocity there, or the velocity scaling c of the demonstration (from c = 0.3); or,
with `auto`, the one of them that best explains the observed deviation from the plan
(`stages.evaluate.choice`).
"""
