"""The nonparametric model (§4): locally weighted regression, its gradients and its CV."""

from __future__ import annotations

import numpy as np
import pytest

from stages.errors import InputError
from stages.fit.lwr import BandwidthSearch, LocallyWeightedRegression, tune_bandwidths

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics

RNG = np.random.default_rng(7)


def smooth_function(x: np.ndarray) -> np.ndarray:
    """A known smooth function of an angle (periodic) and a second input."""
    return np.sin(x[:, 0]) + 0.5 * x[:, 1] ** 2


def smooth_gradient(x: np.ndarray) -> np.ndarray:
    """Its exact gradient."""
    return np.column_stack([np.cos(x[:, 0]), x[:, 1]])


@pytest.fixture(scope="module")
def data():
    x = np.column_stack([RNG.uniform(-np.pi, np.pi, 1500), RNG.uniform(-2, 2, 1500)])
    return x, smooth_function(x) + 0.01 * RNG.standard_normal(1500)


def test_recovers_a_smooth_function_and_its_derivative(data):
    x, y = data
    model = LocallyWeightedRegression(bandwidths=(0.15, 0.15), periodic=(0,), ridge=1e-6)
    model.fit(x, y)
    queries = np.column_stack([RNG.uniform(-2.5, 2.5, 200), RNG.uniform(-1.5, 1.5, 200)])
    fit = model.local_fit(queries)
    # Local linear bias is about h^2 f'' / 2 = 0.01 per input at h = 0.15.
    assert np.abs(fit.value - smooth_function(queries)).max() < 0.04
    assert np.abs(fit.gradient - smooth_gradient(queries)).max() < 0.15
    assert np.sqrt(np.mean((fit.gradient - smooth_gradient(queries)) ** 2)) < 0.05


def test_gradients_are_the_exact_derivatives_of_the_prediction(data):
    x, y = data
    model = LocallyWeightedRegression(bandwidths=(0.4, 0.6), periodic=(0,)).fit(x, y)
    queries = np.column_stack([RNG.uniform(-3, 3, 20), RNG.uniform(-2, 2, 20)])
    fit = model.local_fit(queries)
    eps = 1e-6
    for j in range(2):
        step = eps * np.eye(2)[j]
        plus, minus = model.local_fit(queries + step), model.local_fit(queries - step)
        np.testing.assert_allclose(fit.gradient[:, j], (plus.value - minus.value) / (2 * eps),
                                   atol=1e-6)
        np.testing.assert_allclose(fit.support_gradient[:, j],
                                   (plus.support - minus.support) / (2 * eps), atol=1e-5)


def test_angles_wrap_all_the_way_round(data):
    x, y = data
    model = LocallyWeightedRegression(bandwidths=(0.3, 0.15), periodic=(0,)).fit(x, y)
    queries = np.column_stack([np.full(5, 3.0), np.linspace(-1, 1, 5)])
    turned = queries + np.array([2 * np.pi, 0.0])
    np.testing.assert_allclose(model.predict(turned), model.predict(queries), atol=1e-9)
    # Near the seam (+-pi) both sides of the data are used, so the fit stays accurate.
    seam = np.column_stack([np.full(5, np.pi - 0.01), np.linspace(-1, 1, 5)])
    assert np.abs(model.predict(seam) - smooth_function(seam)).max() < 0.05


def test_query_far_from_all_data_has_no_support_and_no_singular_solve(data):
    x, y = data
    model = LocallyWeightedRegression(bandwidths=(0.2, 0.2), periodic=(0,)).fit(x, y)
    fit = model.local_fit(np.array([[0.0, 50.0]]))
    assert fit.support[0] == 0.0 and np.isfinite(fit.value).all()


def test_an_infinite_bandwidth_leaves_the_input_out(data):
    x, y = data
    wide = np.column_stack([x, RNG.standard_normal(len(y))])
    model = LocallyWeightedRegression(bandwidths=(0.2, 0.2, np.inf), periodic=(0,)).fit(wide, y)
    queries = np.array([[0.5, 0.5, -3.0], [0.5, 0.5, 3.0]])
    fit = model.local_fit(queries)
    assert fit.value[0] == pytest.approx(fit.value[1], abs=1e-12)
    assert np.all(fit.gradient[:, 2] == 0.0)


def test_cross_validation_ranks_an_irrelevant_input_as_irrelevant():
    n = 400
    x = RNG.uniform(-1, 1, (n, 3)) * np.array([3.0, 1.0, 1.0])
    y = np.sin(2 * x[:, 0]) + x[:, 1] + 0.02 * RNG.standard_normal(n)  # input 2 is irrelevant
    search = BandwidthSearch(multipliers=(0.1, 0.25, 0.5, 1.0, 2.0, np.inf), folds=5, sweeps=2,
                             split="shuffled", rule="one_standard_error")
    bandwidths, rmse = tune_bandwidths(x, y, (), 1e-3, search)
    assert np.isinf(bandwidths[2])  # left out
    assert np.isfinite(bandwidths[0]) and bandwidths[0] < 0.5 * x[:, 0].std()  # narrow: relevant
    assert rmse < 0.1


@pytest.mark.parametrize("bandwidths", [(0.0, 1.0), (-1.0, 1.0), (np.nan, 1.0)])
def test_non_positive_bandwidth_is_rejected_with_a_clear_error(data, bandwidths):
    x, y = data
    with pytest.raises(InputError, match="expected every bandwidth > 0"):
        LocallyWeightedRegression(bandwidths=bandwidths).fit(x, y)


def test_the_estimator_clones_and_sets_params_like_any_scikit_learn_estimator():
    from sklearn.base import clone

    model = LocallyWeightedRegression(bandwidths=(0.5,), ridge=0.01)
    copy = clone(model).set_params(bandwidths=(0.25,))
    assert copy.get_params()["bandwidths"] == (0.25,) and model.bandwidths == (0.5,)
    assert copy.get_params()["ridge"] == 0.01


def pendulum_like(x: np.ndarray) -> np.ndarray:
    """A control-affine function of an angle, a velocity and a control: f(s) + g(s) u."""
    return np.sin(x[:, 0]) - 0.1 * x[:, 1] + np.cos(x[:, 0]) * x[:, 2] / 9.81


@pytest.fixture(scope="module")
def below_horizontal():
    """Data from angles below the horizontal only (as after a first trial), random controls."""
    n = 1500
    x = np.column_stack([RNG.uniform(-np.pi, -np.pi / 2, n), RNG.uniform(-3, 3, n),
                         RNG.uniform(-15, 15, n)])
    return x, pendulum_like(x) + 0.002 * RNG.standard_normal(n)


def test_a_control_affine_local_model_extrapolates_the_controls_effect_past_the_data(
        below_horizontal):
    x, y = below_horizontal
    bandwidths = (1.0, 3.0, 30.0)
    affine = LocallyWeightedRegression(bandwidths=bandwidths, periodic=(0,), ridge=1e-6,
                                       affine_in=2).fit(x, y)
    linear = LocallyWeightedRegression(bandwidths=bandwidths, periodic=(0,), ridge=1e-6).fit(x, y)
    # Above the horizontal the control's effect changes sign (cos > 0): no data there.
    queries = np.column_stack([np.full(7, -1.2), np.zeros(7), np.linspace(-15, 15, 7)])
    truth = pendulum_like(queries)
    assert np.abs(affine.predict(queries) - truth).max() < 0.1 * np.ptp(truth)
    assert np.abs(linear.predict(queries) - truth).max() > 0.3 * np.ptp(truth)


def test_control_affine_gradients_are_the_derivatives_of_the_prediction(below_horizontal):
    x, y = below_horizontal
    model = LocallyWeightedRegression(bandwidths=(0.6, 2.0, 20.0), periodic=(0,), ridge=1e-8,
                                      affine_in=2).fit(x, y)
    queries = np.column_stack([RNG.uniform(-3, -1.8, 20), RNG.uniform(-2, 2, 20),
                               RNG.uniform(-10, 10, 20)])
    fit = model.local_fit(queries)
    for j, eps in enumerate((1e-6, 1e-6, 1e-5)):
        step = eps * np.eye(3)[j]
        numeric = (model.predict(queries + step) - model.predict(queries - step)) / (2 * eps)
        np.testing.assert_allclose(fit.gradient[:, j], numeric, atol=1e-5)


def test_cross_validation_never_leaves_out_a_required_input():
    n = 300
    x = RNG.uniform(-1, 1, (n, 2))
    y = np.sin(3 * x[:, 0]) + 0.02 * RNG.standard_normal(n)  # input 1 is irrelevant ...
    search = BandwidthSearch(multipliers=(0.25, 1.0, 4.0, np.inf), folds=5, sweeps=1,
                             split="shuffled", rule="one_standard_error")
    free, _ = tune_bandwidths(x, y, (), 1e-3, search)
    kept, _ = tune_bandwidths(x, y, (), 1e-3, search, required=np.array([False, True]))
    assert np.isinf(free[1])  # ... and left out when allowed,
    assert np.isfinite(kept[1])  # but kept (widest that scores as well) when required.


def test_affine_in_must_name_a_non_angle_input(data):
    x, y = data
    with pytest.raises(InputError, match="affine_in"):
        LocallyWeightedRegression(bandwidths=(1.0, 1.0), periodic=(0,), affine_in=0).fit(x, y)


def test_small_databases_skip_the_kd_tree_and_answer_the_same(data, monkeypatch):
    """Below BRUTE_FORCE_POINTS every point is a candidate; the cutoff leaves the tree's set."""
    from stages.fit import lwr

    x, y = data
    queries = np.column_stack([RNG.uniform(-np.pi, np.pi, 20), RNG.uniform(-2, 2, 20)])
    model = LocallyWeightedRegression(bandwidths=(0.3, 0.4), periodic=(0,), ridge=1e-4,
                                      affine_in=1).fit(x, y)
    monkeypatch.setattr(lwr, "BRUTE_FORCE_POINTS", 0)
    with_tree = model.local_fit(queries)
    monkeypatch.setattr(lwr, "BRUTE_FORCE_POINTS", len(y))
    brute = model.local_fit(queries)
    for field in ("value", "gradient", "support", "support_gradient"):
        np.testing.assert_allclose(getattr(brute, field), getattr(with_tree, field),
                                   rtol=1e-9, atol=1e-12)
