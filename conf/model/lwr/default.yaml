# Locally weighted regression (the nonparametric model; parametric models ignore it).
# Bandwidths per input (theta, theta_dot, x, x_dot, u), in the inputs' units; null: chosen by
# cross-validation on the training set each trial (see `search`).
bandwidths: null
# §7: "the planner needed oversmoothed models": the bandwidths used are the cross-validated
# (or fixed) ones times this factor.
oversmoothing: 2.0
ridge: 0.001  # on the slopes, in bandwidth-scaled units
cutoff: 4.0  # bandwidths; points farther away (weight below exp(-8)) are left out
search:
  # Candidate bandwidths in units of each input's spread on the training set, searched one
  # input at a time by GridSearchCV on contiguous folds; .inf leaves the input out (irrelevant).
  multipliers: [0.25, 0.5, 1.0, 2.0, 4.0, .inf]
  folds: 5
  sweeps: 2
  split: contiguous
