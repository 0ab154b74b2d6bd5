# Locally weighted regression (§4, the nonparametric model; parametric models ignore it;
# docs/models.md).
# Candidate inputs (the paper's: theta, theta_dot, x, x_dot, u); the others are left out.
inputs: [theta, theta_dot, x, x_dot, u]
# Inputs cross-validation may not leave out: the planner acts through the control, and a model
# that ignores it cannot plan. Along the first trial's single trajectory cross-validation
# tends to drop u, and the next plan then repeats the imitation.
required: [u]
# Bandwidths per input (theta, theta_dot, x, x_dot, u), in the inputs' units; null: chosen by
# cross-validation on the training set each trial (see `search`).
bandwidths: null
# The form of each local model. control_affine: linear in the state features and affine in the
# control, y ~ f(s) + g(s) u (a generic property of a force- or acceleration-driven mechanism,
# not Eq. 1's structure); linear: linear in all inputs. The affine form predicts what new
# commands do to the swing's energy far better, which is what the planner asks of it.
local_form: control_affine
# §7: "the planner needed oversmoothed models": the bandwidths used are the cross-validated
# (or fixed) ones times this factor.
oversmoothing: 2.0
ridge: 1.0e-5  # on the slopes, in bandwidth-scaled units; small: shrinking them costs accuracy
cutoff: 4.0  # bandwidths; points farther away (weight below exp(-8)) are left out
search:
  # Candidate bandwidths in units of each input's spread on the training set, searched one
  # input at a time by scikit-learn's GridSearchCV; .inf leaves the input out (irrelevant).
  multipliers: [0.25, 0.5, 1.0, 2.0, 4.0, .inf]
  folds: 5
  sweeps: 2
  # Which rows each fold holds out: trials (whole trials: is a new trajectory predicted?
  # contiguous stretches while there is only one trial), contiguous (stretches of
  # trajectories) or shuffled (random frames, fixed seed: the classic leave-out estimate,
  # which rewards interpolating along a trajectory and keeps x as a proxy for its phase).
  # trials finds x and x_dot irrelevant, as the paper reports (§4).
  split: trials
  # one_standard_error: each input keeps the widest bandwidth within one standard error of
  # the best score (stable choices on few trajectories); best: the best score.
  rule: one_standard_error
