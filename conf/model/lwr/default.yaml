# Locally weighted regression (the nonparametric model; parametric models ignore it).
# Bandwidths per input (theta, theta_dot, x, x_dot, u), in the inputs' units; null: chosen by
# cross-validation on the training set each trial (see `search`).
# Candidate inputs (the paper's: theta, theta_dot, x, x_dot, u); the others are left out.
inputs: [theta, theta_dot, x, x_dot, u]
bandwidths: null
# §7: "the planner needed oversmoothed models": the bandwidths used are the cross-validated
# (or fixed) ones times this factor.
oversmoothing: 2.0
ridge: 0.001  # on the slopes, in bandwidth-scaled units
cutoff: 4.0  # bandwidths; points farther away (weight below exp(-8)) are left out
search:
  # Candidate bandwidths in units of each input's spread on the training set, searched one
  # input at a time by scikit-learn's GridSearchCV; .inf leaves the input out (irrelevant).
  multipliers: [0.25, 0.5, 1.0, 2.0, 4.0, .inf]
  folds: 5
  sweeps: 2
  # Which rows each fold holds out: shuffled (random frames, fixed seed: the classic
  # leave-out estimate), contiguous (stretches of trajectories) or trials (whole trials).
  # Measured on one-pump seeds 0-4 (trials to success, 8 at most): shuffled 5,5,7,8,5;
  # contiguous none of 5 by trial 8 (3 of 5 with rule=best); trials 2 of 5 (3 with best). Contiguous folds are the ones that find x
  # and x_dot irrelevant, as the paper reports; shuffled ones keep x as a narrow proxy for the
  # phase of a trajectory.
  split: shuffled
  # one_standard_error: each input keeps the widest bandwidth within one standard error of
  # the best score (stable choices on few trajectories); best: the best score.
  rule: one_standard_error
