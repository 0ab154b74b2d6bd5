"""Planning on the nonparametric model (§4, §6.1, §7): exact Jacobians and the data support."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from test_balance import PAPER_EQ3, PAPER_EQ4_Q, PAPER_EQ4_R

from pipeline import io
from pipeline.settings.fit import local_model as local_model_settings
from pipeline.settings.plan import planner as planner_settings
from stages.fit.balance import balance_gain
from stages.fit.closed_loop import catch_hand_response
from stages.fit.nonparametric import fit_nonparametric
from stages.plan.knots import knot_basis
from stages.plan.predictors import theta_dot_model
from stages.plan.problem import plan_problem
from stages.plan.rollout import rollout
from stages.plan.support import DataSupport, support_residuals
from stages.plan.swing_up import plan_swing_up
from stages.plan.target import adjusted_target
from stages.vocabulary import BalancePolicy, TaskModel

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics

START = np.array([-np.pi, 0.0, 0.0, 0.0])
EQ1 = TaskModel(kind="parametric", alpha1=0.006, alpha2=0.55, n_frames=57)


@pytest.fixture(scope="module")
def database(job):
    """The training rows after the imitation trial of the session's job (a real trial)."""
    folder, _ = job
    return io.read_npz(folder / "trials" / "1" / "database.npz")["rows"]


@pytest.fixture(scope="module")
def lwr_model(database):
    """The nonparametric model fitted to it, bandwidths by cross-validation."""
    from pipeline.config import compose

    config = compose(["model=nonparametric"])
    return fit_nonparametric(database, local_model_settings(config), str(config.model.angle_at))


def test_cross_validated_model_reports_its_bandwidths(lwr_model, database):
    assert lwr_model.kind == "nonparametric" and lwr_model.n_frames == len(database)
    assert set(lwr_model.cv_bandwidths) == {"theta", "theta_dot", "x", "x_dot", "u"}
    for name, value in lwr_model.bandwidths.items():  # null: the input is left out
        cv = lwr_model.cv_bandwidths[name]
        assert (value is None) == (cv is None) or np.isinf(cv)
        if value is not None and np.isfinite(cv):
            assert value == pytest.approx(2.0 * cv)  # the oversmoothing factor
    assert lwr_model.bandwidths["theta"] is not None  # the angle always matters
    assert 0 < lwr_model.cv_rmse < 1.0


def _knots(demo):
    _, basis = knot_basis(demo.transition, 6)
    return basis, np.linalg.lstsq(basis, demo.swing_accel, rcond=None)[0]


def test_rollout_and_support_jacobians_match_central_differences(demo, lwr_model, database):
    predict = theta_dot_model(lwr_model, database)
    basis, knots = _knots(demo)
    run = rollout(predict, START, basis @ knots, basis)
    assert run.support is not None and run.support.shape == (demo.transition,)
    step = 1e-5
    for j in range(0, knots.size, 3):
        dq = np.zeros_like(knots)
        dq[j] = step
        plus = rollout(predict, START, basis @ (knots + dq))
        minus = rollout(predict, START, basis @ (knots - dq))
        np.testing.assert_allclose(run.sensitivities[:, :, j],
                                   (plus.states - minus.states) / (2 * step), atol=1e-4)
        np.testing.assert_allclose(run.support_jacobian[:, j],
                                   (plus.support - minus.support) / (2 * step), atol=1e-5)


def test_support_term_is_zero_with_data_and_its_jacobian_is_exact(demo, lwr_model, database):
    predict = theta_dot_model(lwr_model, database)
    basis, knots = _knots(demo)
    run = rollout(predict, START, basis @ knots, basis)
    residuals, _ = support_residuals(run, DataSupport(weight=100.0, min_relative=1e-6))
    assert np.all(residuals == 0.0)  # everywhere supported at this threshold
    off, _ = support_residuals(run, DataSupport(weight=0.0, min_relative=1.0))
    assert off.size == 0
    strict = DataSupport(weight=100.0, min_relative=2.0)  # twice the typical support
    residuals, jacobian = support_residuals(run, strict)
    assert np.all(residuals >= 0) and residuals.max() > 0
    step = 1e-5
    for j in range(0, knots.size, 4):
        dq = np.zeros_like(knots)
        dq[j] = step
        plus = support_residuals(rollout(predict, START, basis @ (knots + dq), basis), strict)[0]
        minus = support_residuals(rollout(predict, START, basis @ (knots - dq), basis), strict)[0]
        np.testing.assert_allclose(jacobian[:, j], (plus - minus) / (2 * step), atol=1e-4)


def test_the_support_term_keeps_the_plan_where_the_model_has_data(config, demo, lwr_model,
                                                                 database):
    settings = planner_settings(config)
    target = adjusted_target(demo, 0.0, 0.0)
    plans = {}
    for weight in (0.0, 1e4):
        tuned = replace(settings, support=DataSupport(weight=weight, min_relative=1.2))
        plans[weight] = plan_swing_up(lwr_model, target, START, tuned, database)
    lowest = {}
    for weight, plan in plans.items():
        assert plan.kind == "planned" and np.all(np.isfinite(plan.accel))
        assert np.abs(plan.accel).max() <= config.robot.hand.accel_limit_m_s2 + 1e-9
        run = rollout(theta_dot_model(lwr_model, database), START, plan.accel)
        lowest[weight] = run.support.min()
    assert lowest[1e4] > lowest[0.0]


@pytest.mark.parametrize("kind", ["parametric", "nonparametric"])
def test_the_solvers_compressed_system_is_the_plans_least_squares(config, demo, lwr_model,
                                                                  database, kind):
    # Every term on: workspace (the knots pushed out), the catch (one taking the hand twice as
    # far as the paper's Eq. 5), data support, step trust region.
    policy = BalancePolicy(PAPER_EQ3, balance_gain(PAPER_EQ3, PAPER_EQ4_Q, PAPER_EQ4_R))
    catch = 2.0 * catch_hand_response(policy, 180)
    settings = replace(planner_settings(config), step_weight=0.5,
                       support=DataSupport(weight=100.0, min_relative=2.0),
                       catch_response=tuple(map(tuple, catch.tolist())))
    model = lwr_model if kind == "nonparametric" else EQ1
    problem = plan_problem(model, adjusted_target(demo, 0.0, 0.0), START, settings, database,
                           0.8 * demo.swing_accel)
    knots = 1.6 * problem.seed
    residuals, jacobian = problem.residuals_and_jacobian(knots)
    hand = rollout(problem.predict, START, problem.hand_basis @ knots).states[-1, 2:]
    limit = settings.workspace_m - settings.workspace_margin_m
    assert np.abs(catch @ hand).max() > limit  # the catch term is active
    # The local models' kernel is cut off at 4 bandwidths: central differences see its steps.
    step, tolerance = (1e-5, 1e-3) if kind == "nonparametric" else (1e-6, 1e-5)
    for j in range(knots.size):
        dq = np.zeros_like(knots)
        dq[j] = step
        numeric = (problem.residuals_and_jacobian(knots + dq)[0]
                   - problem.residuals_and_jacobian(knots - dq)[0]) / (2 * step)
        np.testing.assert_allclose(jacobian[:, j], numeric, rtol=tolerance,
                                   atol=tolerance * np.abs(numeric).max())
    small, small_jacobian = problem.system(knots)
    assert small.shape == (knots.size + 1,) and small_jacobian.shape == (knots.size + 1, knots.size)
    # The same cost, gradient and Gauss-Newton matrix: the solver's steps are the same.
    assert small @ small == pytest.approx(residuals @ residuals, rel=1e-12)
    gradient = jacobian.T @ residuals
    np.testing.assert_allclose(small_jacobian.T @ small, gradient,
                               atol=1e-9 * np.abs(gradient).max())
    gauss_newton = jacobian.T @ jacobian
    np.testing.assert_allclose(small_jacobian.T @ small_jacobian, gauss_newton,
                               atol=1e-9 * np.abs(gauss_newton).max())
