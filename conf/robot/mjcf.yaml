# A MuJoCo model of your own: a pole on a horizontally moving base (docs/own-robot.md).
#   python -m pipeline.run robot=mjcf robot.path=FILE robot.slider=NAME robot.hinge=NAME
# The model needs a limited slide joint (horizontal; its range, which must contain 0, is the
# hand's workspace), an unlimited hinge on a body the slider moves, its axis horizontal and
# perpendicular to the slider, no other degrees of freedom, an actuator on the slider (a motor,
# a position servo or a general actuator with affine gain and bias) and gravity 9.81; a timestep
# that does not divide 1/60 s is replaced by the longest that does and is not longer (one line
# says so). theta = 0 is wherever the pole's centre of mass is above the hinge.
# The executor drives it by inverse dynamics on the model's own mass matrix (a position servo:
# around the reference it tracks); the hand's limits and the pendulum's length come from the
# model. The built robot's hand, servo lag, pendulum and physics_hz values are not used.
defaults:
  - default
  - _self_

name: mjcf
path: ???  # the model file, relative to the project root
slider: slider
hinge: hinge
actuator: null  # null: the only actuator on the slider
hand:
  workspace_m: null  # null: the slider's range (the nearer end); a value inside it narrows it
  accel_limit_m_s2: null  # null: half what the actuator's force limit gives the moving mass
servo:
  # PD on the hand's reference [N/m, N s/m] added to the inverse dynamics of a force actuator
  # (a position servo corrects with its own gains).
  kp: 1500.0
  kv: 70.0
estimator:
  length_m: null  # the model's pendulum, I / (m l_c) about the hinge
