# The default robot with a hand that cannot push hard: its actuator saturates at 30 N (the
# default allows 90 N), about 18 m/s^2 for the hand alone where swing-up plans ask for up to
# 30. Balancing needs far less and is unaffected. While the force is saturated the servo's
# reference runs ahead of the hand, and the hand catches up after the command has dropped: the
# pendulum gets its push late and too strong. That depends on the arm's own state (how far
# the reference is ahead), which neither Eq. 1 nor the nonparametric model's inputs contain,
# the paper's reason for its nonparametric stalls (§6.3). Plans that overshoot keep
# overshooting; scaling the whole demonstration down (adjust=c) brings the plan back to
# accelerations the hand can follow.
defaults:
  - default
  - _self_

name: saturating
servo:
  force_limit_n: 30.0
