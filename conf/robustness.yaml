# The robustness study (`python -m pipeline.robustness`, beyond the paper; docs/robustness.md):
# the learner, and a model-free baseline beside it, on many plants drawn from ranges around the
# robot of each learner configuration. Override anything on the command line, e.g.
#   python -m pipeline.robustness plants=10 seed=1 n_jobs=2 large.plants=0
#   python -m pipeline.robustness '+learners.nonparametric=["model=nonparametric","adjust=c"]'
# (a learner's overrides are quoted strings: Hydra reads an unquoted `=` inside a list as an error)
#   python -m pipeline.robustness mode=sensitivity n_jobs=2   # one parameter at a time
# draws: plants drawn from `ranges` (below); sensitivity: the benchmark of `sensitivity`, each
# parameter varied alone around the first learner configuration's robot, that learner and the
# 8-trial baseline on every value (writes outputs/sensitivity/ unless --out)
mode: draws
plants: 50  # plants drawn
seed: 0  # the draws, and each plant's job seed (demonstration and vision noise), derive from it
n_jobs: -1  # worker processes over plants and methods; -1: one per core
trials: 8  # real trials per plant for every method (the learner's trials.max)
# Uniform ranges. Scales multiply the configuration's robot values (conf/robot): the rod
# length (the tip sits at its end), the tip mass, the hinge's dry friction, both vision noises
# (angle and position); the servo lag and the vision delay are absolute (s).
ranges:
  length_scale: [0.8, 1.2]
  tip_mass_scale: [0.5, 1.5]
  friction_scale: [0.0, 3.0]
  servo_lag_s: [0.01, 0.04]
  vision_delay_s: [0.08, 0.16]
  vision_noise_scale: [0.5, 2.0]
# Learner configurations by name: Hydra overrides of conf/config.yaml (tracking off, trials.max
# set by `trials`). The first one's demonstration, knots and evaluation are also the baseline's.
learners:
  # parametric model, one-pump demonstration, delta_theta adjustment; the balance controller
  # designed for the servo the trials show, the estimator's length calibrated on them where
  # they contradict the designer's and its pendulum's losses fitted to them, Eq. 1's u chosen
  # on trial 1 (model.hand_from=auto), the plan handing over a hand its catch keeps inside the
  # workspace (planner.catch_horizon_s)
  default: []
  # the paper's own choices: its balance (Eq. 3 whole, Eq. 4's weights throughout) for a hand
  # that does what it is told, the designer's estimator pendulum throughout, Eq. 1 on the
  # commands, plans blind to the catch
  paper: ["balance=paper", "balance.servo_model=false", "robot.estimator.calibrate_length=false",
          "robot.estimator.calibrate_losses=false",
          "model.hand_from=commands", "planner.catch_horizon_s=0"]
  # Eq. 1 on the hand's own (encoder) accelerations always, the plan driving the hand
  # through the servo identified on the trials
  through_servo: ["model.hand_from=encoders"]
# The model-free baseline: the cross-entropy method on the planner's spline knots (the same
# knot spacing over the demonstration's swing-up), from the demonstration's knots, every
# candidate scored by a real trial's Eq. 6 cost. The first generation holds the demonstration's
# knots themselves and population - 1 samples; each next mean is that of the elites, the
# spread moves towards theirs by std_smoothing.
cem:
  population: 4  # 8 trials: two generations of 4
  elites: 2
  sigma_m_s2: 3.0  # initial spread of every knot (hand acceleration, m/s^2)
  std_smoothing: 0.5
# What the baseline would need: the same method with a larger budget, on the first plants only
# (plants: 0 skips it).
large:
  plants: 10
  trials: 100
  population: 10
  elites: 3
# The sensitivity benchmark (mode=sensitivity; docs/robustness.md#sensitivity), in the style of
# RealAIGym's robustness leaderboard: each criterion varies one plant parameter over its values,
# every other one nominal (the learner configuration's robot), and the learner keeps its
# nominal assumptions (the estimator's pendulum, the balance weights, the servo's feed-forward
# mass). Success: within `trials`; the score is the mean of the criteria's success fractions.
sensitivity:
  seeds: 2  # job seeds seed, seed + 1, ... on every value
  # The disturbance's kick, this long after the balance controller took over: after the
  # catch's own excursion of the hand (about 0.7 s on the robot); success for it is the
  # pendulum still balanced over the trial's last second (`stages.evaluate.balanced_at_end`).
  kick_at_s: 2.0
  values:  # scales multiply the robot's values; servo_lag_s and vision_delay_s are absolute (s)
    length_scale: [0.5, 0.67, 0.83, 1.0, 1.17, 1.33, 1.5]  # the rod (the tip at its end)
    tip_mass_scale: [0.5, 0.67, 0.83, 1.0, 1.17, 1.33, 1.5]
    friction_scale: [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]  # the hinge's dry friction
    damping_scale: [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]  # the hinge's viscous damping
    hand_mass_scale: [0.5, 0.67, 0.83, 1.0, 1.17, 1.33, 1.5]  # the servo's feed-forward keeps 1
    servo_lag_s: [0.0, 0.005, 0.01, 0.015, 0.02, 0.03, 0.04]
    vision_delay_s: [0.06, 0.08, 0.1, 0.12, 0.14, 0.16, 0.18]
    vision_noise_scale: [0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0]  # angle and position noise
    kick_rad_s: [0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0]  # added to theta_dot at kick_at_s
