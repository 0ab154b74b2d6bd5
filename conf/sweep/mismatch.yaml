# @package _global_
# The two-pump demonstration on the robot presets that do not match the models (§6.2-6.3):
# `drag` (air drag, quadratic in the swing's speed; Eq. 1 has linear damping only) and
# `saturating` (a hand actuator that saturates, leaving the arm in a state no model input
# shows). Both models, pure model-based learning and both task-level strategies, seeds 0-9.
# See conf/sweep/paper.yaml for the report over both sweeps.
defaults:
  - override /hydra/launcher: cores  # joblib, one worker per core

hydra:
  sweep:
    dir: outputs/paper/mismatch-${now:%Y-%m-%d_%H-%M-%S}
  sweeper:
    params:
      robot: drag,saturating
      demo: two_pump
      model: parametric,nonparametric
      adjust: none,delta_theta,c
      seed: range(10)
