# The robustness study (`python -m pipeline.robustness`, beyond the paper; docs/robustness.md):
# the learner, and a model-free baseline beside it, on many plants drawn from ranges around the
# robot of each learner configuration. Override anything on the command line, e.g.
#   python -m pipeline.robustness plants=10 seed=1 n_jobs=2 large.plants=0
#   python -m pipeline.robustness '+learners.nonparametric=["model=nonparametric","adjust=c"]'
# (a learner's overrides are quoted strings: Hydra reads an unquoted `=` inside a list as an error)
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
  # they contradict the designer's, Eq. 1's u chosen on trial 1 (model.hand_from=auto), the
  # plan handing over a hand its catch keeps inside the workspace (planner.catch_horizon_s)
  default: []
  # the paper's own choices: Eq. 5 for a hand that does what it is told, the designer's
  # estimator pendulum throughout, Eq. 1 on the commands, plans blind to the catch
  paper: ["balance.servo_model=false", "robot.estimator.calibrate_length=false",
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
