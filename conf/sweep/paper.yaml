# @package _global_
# The paper's experiment on the default robot as one Hydra multirun (§6.1-6.3): both models,
# both demonstrations, pure model-based learning and both direct task-level strategies, seeds
# 0-9, on the joblib launcher (one worker per core); `+sweep=mismatch` runs the two-pump
# demonstration on the robot presets whose mismatch with the models makes learning stall.
#
#   python -m pipeline.run -m +sweep=paper
#   python -m pipeline.run -m +sweep=mismatch
#   python -m pipeline.report outputs/paper --out outputs/paper/report
#
# Any setting can still be overridden or narrowed on the command line, e.g. `seed=0,1`.
defaults:
  - override /hydra/launcher: cores  # joblib, one worker per core

hydra:
  sweep:
    dir: outputs/paper/default-${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    params:
      demo: one_pump,two_pump
      model: parametric,nonparametric
      adjust: none,delta_theta,c
      seed: range(10)
