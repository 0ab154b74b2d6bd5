"""Locally weighted regression (Atkeson, Moore & Schaal 1997), the paper's nonparametric model.

Every query gets its own local *linear* model, fitted by weighted least squares to the stored
data with Gaussian weights in a per-input metric (one bandwidth per input) and a ridge term on
the slopes, so that a query with few or collinear neighbours never needs a singular solve. The
prediction's exact derivatives with respect to the query (the weights move with it) are what
the planner's gradients need. Angles (`periodic` inputs) are compared by their wrapped difference
and enter the local model as (sin, cos), so a pendulum that goes all the way round meets its own
data again.

The estimator follows the scikit-learn API (fit/predict, get_params/set_params), so that
scikit-learn's model selection tunes its bandwidths (`tune_bandwidths`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree
from sklearn.base import BaseEstimator, RegressorMixin
from sklearn.model_selection import GridSearchCV, GroupKFold, KFold

from stages.errors import InputError
from stages.fit.bandwidths import BandwidthSearch

BRUTE_FORCE_POINTS = 1000  # up to this many stored points, no KD-tree (see `_neighbours`)


@dataclass(frozen=True)
class LocalFit:
    """LWR answers for a batch of queries: value, gradient, and the data support (§4).

    `support` is the total kernel weight of the stored points at the query, a count of the
    data nearby (about 1 per point within a bandwidth); `support_gradient` its derivative.
    """

    value: np.ndarray  # (Q,)
    gradient: np.ndarray | None  # (Q, D); None when not asked for
    support: np.ndarray  # (Q,)
    support_gradient: np.ndarray | None  # (Q, D); None when not asked for


def wrapped(difference: np.ndarray) -> np.ndarray:
    """An angle difference wrapped into [-pi, pi)."""
    return (difference + np.pi) % (2 * np.pi) - np.pi


class LocallyWeightedRegression(RegressorMixin, BaseEstimator):
    """Local linear regression with Gaussian weights, a ridge on the slopes and exact gradients.

    `bandwidths` are per input, in the input's units, and `inf` leaves an input out (neither
    in the distance nor in the local linear model); `periodic` lists inputs that are angles;
    `ridge` regularises the slopes in bandwidth-scaled units; points beyond `cutoff` bandwidths
    (weight below exp(-cutoff**2 / 2)) are left out, found by brute force up to
    BRUTE_FORCE_POINTS stored points and with a KD-tree beyond. With `affine_in` (an input
    index, the control) each local model is affine in that input rather than only linear: its
    products with the other local features enter too.
    """

    def __init__(self, bandwidths: tuple[float, ...] = (1.0,), periodic: tuple[int, ...] = (),
                 ridge: float = 1e-3, cutoff: float = 4.0, affine_in: int | None = None):
        """Store the hyperparameters as given (scikit-learn's rule: `fit` checks them)."""
        self.bandwidths = bandwidths
        self.periodic = periodic
        self.ridge = ridge
        self.cutoff = cutoff
        self.affine_in = affine_in

    def _check_hyperparameters(self, n_inputs: int) -> np.ndarray:
        """The bandwidths as an array, or an InputError naming the bad hyperparameter."""
        h = np.asarray(self.bandwidths, dtype=float).ravel()
        if h.size != n_inputs:
            raise InputError(f"LWR bandwidths: {h.size} given, expected one per input ({n_inputs})")
        if not np.all(h > 0):
            raise InputError(f"LWR bandwidths {h.tolist()}: expected every bandwidth > 0 "
                             "(inf leaves an input out)")
        if not (np.isfinite(self.ridge) and self.ridge > 0):
            raise InputError(f"LWR ridge = {self.ridge!r}: expected a value > 0")
        if not (np.isfinite(self.cutoff) and self.cutoff > 0):
            raise InputError(f"LWR cutoff = {self.cutoff!r}: expected a value > 0")
        if any(not 0 <= j < n_inputs for j in self.periodic):
            raise InputError(f"LWR periodic = {self.periodic!r}: expected input indices")
        if self.affine_in is not None and (not 0 <= self.affine_in < n_inputs
                                           or self.affine_in in self.periodic):
            raise InputError(f"LWR affine_in = {self.affine_in!r}: expected the index of a "
                             "non-angle input")
        return h

    def embed(self, x: np.ndarray) -> np.ndarray:
        """Bandwidth-scaled coordinates for the KD-tree, angles as (sin, cos) on their circle.

        The chord between two angles is never longer than their wrapped difference, so a ball
        in these coordinates contains the ball of the same radius in the wrapped metric.
        """
        h = self.bandwidths_
        linear, angular = self.used_[~self.angular_], self.used_[self.angular_]
        return np.hstack([x[:, linear] / h[linear], np.zeros((len(x), 1)),
                          np.sin(x[:, angular]) / h[angular], np.cos(x[:, angular]) / h[angular]])

    def fit(self, X, y) -> LocallyWeightedRegression:  # noqa: N803 (scikit-learn's names)
        """Store the data (LWR is lazy: the local fits happen at query time)."""
        X = np.asarray(X, dtype=float)
        y = np.asarray(y, dtype=float).ravel()
        if X.ndim != 2 or X.shape[0] != y.size or y.size == 0:
            raise InputError(f"LWR fit: expected X (n, d) and y (n,) with n > 0, got "
                             f"{X.shape} and {y.shape}")
        self.bandwidths_ = self._check_hyperparameters(X.shape[1])
        self.X_, self.y_ = X, y
        self.n_features_in_ = X.shape[1]
        # Fixed per fit, so that a single query (the planner's rollout) does no set-up work.
        self.used_ = np.flatnonzero(np.isfinite(self.bandwidths_))
        self.angular_ = np.isin(self.used_, self.periodic)
        self.affine_ = self.affine_in is not None and self.affine_in in self.used_
        # The stored angles' (sin, cos), the local models' features, computed once.
        angles = X[:, self.used_[self.angular_]]
        self.sin_, self.cos_ = np.sin(angles), np.cos(angles)
        self.stored_ = X[:, self.used_]
        self.h_ = self.bandwidths_[self.used_]
        self.linear_ = ~self.angular_
        # The same selections as integer indices and their bandwidths: a query indexes with
        # them a dozen times, and a boolean mask is converted to indices at every use.
        self.angular_cols_, self.linear_cols_ = (np.flatnonzero(self.angular_),
                                                 np.flatnonzero(self.linear_))
        self.angular_inputs_ = self.used_[self.angular_cols_]
        self.linear_inputs_ = self.used_[self.linear_cols_]
        self.angular_h_, self.linear_h_ = self.h_[self.angular_cols_], self.h_[self.linear_cols_]
        n_linear, n_angular = int(self.linear_.sum()), int(self.angular_.sum())
        self.n_linear_, self.n_angular_ = n_linear, n_angular
        width = 1 + n_linear + 2 * n_angular
        if self.affine_:
            self.control_ = int(np.flatnonzero(self.used_ == self.affine_in)[0])
            others = np.flatnonzero(~self.angular_)
            self.others_ = others[others != self.control_]
            width += self.others_.size + 2 * n_angular
        # The ridge on the slopes, and a tiny one on the intercept: a query far from all data
        # (no weight) predicts 0 instead of failing.
        self.regulariser_ = np.diag(np.r_[1e-12, np.full(width - 1, self.ridge)])
        self.tree_ = cKDTree(self.embed(X))
        return self

    def _candidates(self, queries: np.ndarray) -> tuple[np.ndarray, ...]:
        """The stored points a query may weigh, with their targets and a validity mask.

        Their used inputs (Q|1, K, d), targets, angles' sin and cos, and the mask (Q, K)
        (None: all valid).

        A database of at most BRUTE_FORCE_POINTS offers all its points to every query, as
        arrays shared by all queries (the cutoff is applied exactly afterwards either way):
        below that, a KD-tree query and the gathers cost more than the distances they save
        (the planner asks one query at a time). Larger ones ask the KD-tree.
        """
        if self.X_.shape[0] <= BRUTE_FORCE_POINTS:
            return self.stored_[None], self.y_[None], self.sin_[None], self.cos_[None], None
        index, mask = self._neighbours(queries)
        return self.stored_[index], self.y_[index], self.sin_[index], self.cos_[index], mask

    def _neighbours(self, queries: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Padded neighbour indices (Q, K) within the cutoff (KD-tree) and their validity mask."""
        found = self.tree_.query_ball_point(self.embed(queries), self.cutoff, return_sorted=False)
        if queries.shape[0] == 1:
            found = [found[0]]
        width = max(1, max(len(f) for f in found))
        index = np.zeros((len(found), width), dtype=np.intp)
        mask = np.zeros((len(found), width), dtype=bool)
        for q, f in enumerate(found):
            index[q, : len(f)] = f
            mask[q, : len(f)] = True
        return index, mask

    def local_fit(self, X, derivatives: bool = True) -> LocalFit:  # noqa: N803
        """The local linear fits at the queries: prediction, exact gradient and data support.

        Without `derivatives` only the prediction and the support are computed (the gradients
        are None): what `predict`, and so cross-validation, needs, in about half the time.

        With z_i = (x_i - q) / h (angles wrapped), weights w_i = exp(-|z_i|^2 / 2), and the
        local model y ~ b0 + b.f_i, f_i = (phi(x_i) - phi(q)) / h, fitted with a ridge on b,
        the prediction is b0 and

            d y / d q_j = b . d phi / d q_j / h_j + sum_i w_i r_i s_i z_ij / h_j,

        with r_i the local residual and s_i = [A^-1 e0] . [1, f_i] (A the regularised normal
        matrix): the slope, plus the change of the fit as the weights move with the query.
        phi is the identity, except that an angle enters as (sin, cos): its local model then
        extrapolates along the circle (gravity's sin(theta) is linear in it) instead of along
        a straight line in theta, which beyond the data overstates how gravity grows.
        With `affine_in`, the products of the centred control with the other features vanish
        at the query: the prediction is still b0, and the gradient keeps this form (exactly
        so without the ridge, which mixes the reparametrised slopes at order `ridge`).
        """
        queries = np.atleast_2d(np.asarray(X, dtype=float))
        used, angular, linear, h = self.used_, self.angular_cols_, self.linear_cols_, self.h_
        stored, y, stored_sin, stored_cos, mask = self._candidates(queries)
        at = queries[:, None, used]
        q_angle = queries[:, self.angular_inputs_]
        q_sin, q_cos = np.sin(q_angle), np.cos(q_angle)
        diff = stored - at
        diff[..., angular] = wrapped(diff[..., angular])
        z = diff / h
        distance2 = (z * z).sum(axis=2)
        within = distance2 <= self.cutoff**2
        w = np.where(within if mask is None else within & mask, np.exp(-0.5 * distance2), 0.0)
        a_h = self.angular_h_
        # The local features written into one array (fewer numpy calls than a concatenation:
        # a planner's rollout asks one query at a time, and numpy's per-call overhead is most
        # of such a query's time).
        n_linear, n_angular = self.n_linear_, self.n_angular_
        design = np.empty(z.shape[:2] + (self.regulariser_.shape[0],))
        design[..., 0] = 1.0
        sin_at, cos_at = 1 + n_linear, 1 + n_linear + n_angular
        end = cos_at + n_angular
        design[..., 1:sin_at] = z[..., linear]
        design[..., sin_at:cos_at] = (stored_sin - q_sin[:, None, :]) / a_h
        design[..., cos_at:end] = (stored_cos - q_cos[:, None, :]) / a_h
        if self.affine_:
            # Products of the centred control with the other local features: the local model
            # is affine in the control, y ~ f(s) + g(s) u, with g varying across the kernel
            # as well (a hand's effect on the pendulum changes with its angle).
            u = z[..., self.control_:self.control_ + 1]
            others = end + self.others_.size
            design[..., end:others] = u * z[..., self.others_]
            design[..., others:] = u * design[..., sin_at:end]
        # Batched matrix products rather than einsum: these small per-query systems are where
        # the planner's rollouts and the cross-validation spend their time.
        weighted_t = (design * w[..., None]).transpose(0, 2, 1)
        normal = weighted_t @ design + self.regulariser_  # (see `fit`)
        # One solve for the fit (rhs) and for A^-1 e0 (the weights' effect on the prediction).
        rhs = np.zeros(normal.shape[:2] + (2 if derivatives else 1,))
        rhs[..., 0] = (weighted_t @ y[..., None])[..., 0]
        support = w.sum(axis=1)
        if not derivatives:
            beta = np.linalg.solve(normal, rhs)[..., 0]
            return LocalFit(value=beta[:, 0], gradient=None, support=support,
                            support_gradient=None)
        rhs[:, 0, 1] = 1.0
        solved = np.linalg.solve(normal, rhs)
        beta = solved[..., 0]
        fitted_and_s = design @ solved  # (Q, K, 2): the fit at each point, and s_i
        # sum_i w_i r_i s_i z_i (the moving weights' term) and sum_i w_i z_i (the support's
        # gradient) in one product.
        weights = np.empty((len(queries), 2, w.shape[1]))
        weights[:, 0] = w * (y - fitted_and_s[..., 0]) * fitted_and_s[..., 1]
        weights[:, 1] = w
        moving = weights @ z / h
        gradient = np.zeros(queries.shape)
        support_gradient = np.zeros(queries.shape)
        gradient[:, self.linear_inputs_] = (beta[:, 1:sin_at] / self.linear_h_
                                            + moving[:, 0, linear])
        gradient[:, self.angular_inputs_] = ((beta[:, sin_at:cos_at] * q_cos
                                              - beta[:, cos_at:end] * q_sin) / a_h
                                             + moving[:, 0, angular])
        support_gradient[:, used] = moving[:, 1]
        return LocalFit(value=beta[:, 0], gradient=gradient, support=support,
                        support_gradient=support_gradient)

    def predict(self, X) -> np.ndarray:  # noqa: N803
        """The LWR prediction at each query."""
        return self.local_fit(X, derivatives=False).value


def input_spread(X: np.ndarray, periodic: tuple[int, ...]) -> np.ndarray:
    """Each input's standard deviation (angles: of their wrapped difference from the mean)."""
    spread = X.std(axis=0)
    for j in periodic:
        mean = np.arctan2(np.sin(X[:, j]).mean(), np.cos(X[:, j]).mean())
        spread[j] = wrapped(X[:, j] - mean).std()
    return np.where(spread > 1e-9, spread, 1.0)


def cross_validation_folds(split: str, n_folds: int, groups: np.ndarray | None):
    """The folds of the bandwidth search and the groups to split by.

    "contiguous": stretches of the stored rows (whole parts of trajectories); "shuffled":
    random frames (fixed seed), the classic leave-out estimate, which rewards interpolating
    along a trajectory; "trials": whole trials held out (`groups`), which asks whether a new
    trajectory is predicted, falling back to contiguous stretches while there is one trial.
    """
    if split == "trials" and groups is not None and np.unique(groups).size >= 2:
        return GroupKFold(n_splits=min(n_folds, np.unique(groups).size)), groups
    if split == "shuffled":
        return KFold(n_splits=n_folds, shuffle=True, random_state=0), None
    return KFold(n_splits=n_folds), None


def tune_bandwidths(X: np.ndarray, y: np.ndarray, periodic: tuple[int, ...], ridge: float,
                    search: BandwidthSearch, groups: np.ndarray | None = None,
                    used: np.ndarray | None = None, required: np.ndarray | None = None,
                    affine_in: int | None = None) -> tuple[np.ndarray, float]:
    """Per-input bandwidths by cross-validation: (bandwidths, cross-validated RMSE).

    scikit-learn's GridSearchCV scores candidates on the folds of `search.split` (see
    `cross_validation_folds`), one input at a time over `search.multipliers` times the input's
    spread, repeated `search.sweeps` times, starting from the widest. With the default rule
    each input keeps the widest bandwidth whose score is within one standard error of the best
    (the one-standard-error rule): along a few trajectories the inputs change together and the
    best score alone picks relevances at random. A multiplier `inf` leaves the input out:
    cross-validation then says whether it matters at all (an input left in, however wide its
    kernel, keeps a local linear slope, which along a few trajectories can be spurious and
    which the planner would exploit). Inputs not `used` are left out without a search;
    `required` ones are never left out (the planner acts through the control: a model that
    ignores it cannot plan). `affine_in` is the estimator's (see `LocallyWeightedRegression`).
    """
    spread = input_spread(X, periodic)
    candidates = np.sort(np.asarray(search.multipliers, dtype=float))
    used = np.ones(X.shape[1], dtype=bool) if used is None else np.asarray(used, dtype=bool)
    finite = candidates[np.isfinite(candidates)]
    required = np.zeros(X.shape[1], dtype=bool) if required is None else np.asarray(required, bool)
    if required[used].any() and finite.size == 0:
        raise InputError("LWR search multipliers are all inf: a required input needs a finite one")
    current = np.where(used, np.where(required, finite[-1], candidates[-1]), np.inf)
    folds, groups = cross_validation_folds(search.split, min(search.folds, len(y)), groups)
    score = np.nan
    for _ in range(search.sweeps):
        for j in np.flatnonzero(used):
            grid = []
            options = finite if required[j] else candidates
            for m in options:
                trial = current.copy()
                trial[j] = m
                grid.append(tuple(trial * spread))
            estimator = LocallyWeightedRegression(periodic=periodic, ridge=ridge,
                                                  affine_in=affine_in)
            cv = GridSearchCV(estimator,
                              {"bandwidths": grid}, scoring="neg_mean_squared_error", cv=folds,
                              refit=False).fit(X, y, groups=groups)
            chosen = (int(np.argmax(cv.cv_results_["mean_test_score"])) if search.rule == "best"
                      else widest_within_one_standard_error(cv.cv_results_, cv.n_splits_))
            current[j] = options[chosen]
            score = float(np.sqrt(-cv.cv_results_["mean_test_score"][chosen]))
    return current * spread, score


def widest_within_one_standard_error(results: dict, n_folds: int) -> int:
    """Index of the last (widest) candidate scoring within one standard error of the best."""
    mean = np.asarray(results["mean_test_score"])
    standard_error = np.asarray(results["std_test_score"]) / np.sqrt(n_folds)
    best = int(np.argmax(mean))
    return int(np.flatnonzero(mean >= mean[best] - standard_error[best])[-1])
