# §6.1 trajectory optimisation: hand acceleration as a cubic spline through knots, Eq. 6 cost
# over a rollout of the learned model, Levenberg-Marquardt-style least squares on the knots
# with the exact Jacobian from forward sensitivities, seeded with the demonstration.
knot_spacing_frames: 6
# Eq. 6 weights on the deviation (theta, theta_dot, x, x_dot) from the demonstration. With
# identity weights and R = 1 in SI units the optimum is not to swing up at all: the effort term
# (m/s^2, tens per frame) swamps the angle error (rad). Angle tracking dominates here.
weights:
  theta: 10.0
  theta_dot: 0.3
  x: 3.0
  x_dot: 0.3
control_weight: 0.0005
# The transition state (the last planned frame) carries the weight it needs so that the
# optimum ends in the capture region; the demo-seeded local optimum otherwise stops short.
# The hand's velocity there counts as much as the pendulum's: the balance controller inherits
# it, and with a light x_dot weight plans handed over a fast hand that LQR then ran into the
# workspace limit.
transition_weights:
  theta: 2000.0
  theta_dot: 50.0
  x: 20.0
  x_dot: 50.0
workspace_margin_m: 0.05  # m, plans keep this far inside the workspace (stiff penalty below)
workspace_weight: 1000000.0
# ... and so does the point where the hand would stop, braking at this fraction of its
# acceleration limit: the balance controller inherits the hand's speed at the transition.
braking_fraction: 0.5
# ... and so does the balance controller's catch of the hand handed over at the transition:
# the hand's positions over this long of the catch (Eq. 3 closed by the Eq. 5 gain of the
# trial's model, the pendulum upright: `stages.fit.catch_hand_response`), linear in the
# transition's x and x_dot, keep inside the workspace as the plan's own do. Beyond the paper:
# the demonstrated hand-over, fast towards the limit, runs the catch of long, slow pendulums
# into the limit, and the LQR brakes the hand only by leaning the pendulum against it
# (docs/robustness.md). 0: off (the paper's plan).
catch_horizon_s: 3.0
max_iterations: 200
# The data-support term for nonparametric models: planned frames whose model query has a
# total kernel weight S, relative to the median over the stored points, below min_relative
# pay weight * log(min_relative / S)^2. weight 0 turns it off. Parametric models are trusted
# everywhere and ignore it.
support:
  weight: 100.0
  min_relative: 0.5
# Trust region on the step from the last trial's hand motion (the demonstration's before the
# first plan): weight on (u - u_last)^2 per frame, 0 off.
step_weight: 0.0
# Where the planned swing-up ends (beyond the paper). catchable: where the arrival energy is
# midway across the band of arrivals the robot's own catch takes, as the learner knows it (its
# fitted balance policy and servo, the estimator's pendulum, the capture region, the hand's
# limits: stages/execute/catch_model.py), along the demonstration with `parameter` (c or
# delta_theta) from `low` to `high` in steps of `step`; a search's value adds to it. The
# demonstrated transition lies at the top of that band, so a plan the model predicts exactly
# arrives too fast to be caught (docs/models.md). demonstrated: the demonstrated transition, as
# in the paper.
arrival:
  target: catchable
  parameter: c
  low: -0.45
  high: 0.3
  step: 0.05
  wait_s: 1.5  # s after the plan's end the pendulum may take to enter the capture region
