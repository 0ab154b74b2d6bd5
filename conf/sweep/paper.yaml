# @package _global_
# The paper's experiment as one Hydra multirun (§6.1-6.3): both models, both demonstrations,
# pure model-based learning and both direct task-level strategies, on the default robot and on
# the drag preset (its mismatch with Eq. 1 is what makes the two-pump runs stall), seeds 0-9,
# on the joblib launcher (one worker per core):
#
#   python -m pipeline.run -m +sweep=paper
#   python -m pipeline.report outputs/multirun/<time> --out outputs/report-paper
#
# Any setting can still be overridden or narrowed on the command line, e.g. `seed=0,1`.
defaults:
  - override /hydra/launcher: joblib

hydra:
  sweeper:
    params:
      robot: default,drag
      demo: one_pump,two_pump
      model: parametric,nonparametric
      adjust: none,delta_theta,c
      seed: range(10)
  launcher:
    n_jobs: -1
