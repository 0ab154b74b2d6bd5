"""The planning problem: Eq. 6 residuals over the spline knots and their exact Jacobian."""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from stages.plan.hand import hand_motion
from stages.plan.knots import target_knots
from stages.plan.predictors import ThetaDotModel, theta_dot_model
from stages.plan.rollout import hand_sensitivities, rollout
from stages.plan.settings import PlannerSettings
from stages.plan.solver import compressed
from stages.plan.support import support_residuals
from stages.plan.workspace import stopping_point
from stages.vocabulary import Target, TaskModel


@dataclass(frozen=True)
class PlanProblem:
    """Eq. 6 least squares on the spline knots, as `plan_swing_up` solves it.

    `residuals_and_jacobian(q)` gives the residuals whose squared sum is the cost at knots q
    and their exact Jacobian, `system(q)` the same least squares compressed to K + 1 rows
    (what the solver sees: same cost, gradient and Gauss-Newton matrix); `seed` is the
    demonstration's hand motion as knots; `basis` maps knots to per-frame commanded
    accelerations, `hand_basis` to the hand's (through the model's servo, if it has one);
    `bound` is the knots' box (the acceleration limit).
    """

    predict: ThetaDotModel
    start: np.ndarray
    basis: np.ndarray
    hand_basis: np.ndarray  # knots to the hand's accelerations: `basis`, or through a servo
    seed: np.ndarray
    bound: float
    residuals_and_jacobian: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
    system: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]

    def cost(self, knots: np.ndarray) -> float:
        """The cost at `knots` (the squared sum of the residuals)."""
        residuals = self.residuals_and_jacobian(np.asarray(knots, dtype=float))[0]
        return float(residuals @ residuals)


def plan_problem(
    model: TaskModel, target: Target, start: np.ndarray, settings: PlannerSettings,
    rows: np.ndarray | None = None, last_accel: np.ndarray | None = None,
) -> PlanProblem:
    """The planning problem of `plan_swing_up`: Eq. 6 residuals on `model` over spline knots.

    The residuals are Eq6Weights.residuals' (per frame theta, theta_dot, x, x_dot, then the
    transition state, then the effort), the workspace term, the catch term (the balance
    controller's hand positions from the transition's hand, `settings.catch_response`, beyond
    the same limit), the data-support term and the step term. Those of the hand's tracking,
    the effort and the step are affine in the knots (the hand moves with the planned
    acceleration whatever the model says): their Jacobian is constant, and so is its part of
    the Gram matrix `system` is factorised from; each evaluation computes only the rest (the
    pendulum's, the workspace, catch and data-support terms).

    The step trust region applies when `last_accel` covers the same horizon (a change of c
    changes it: then there is no last motion on this clock to stay near).
    """
    predict = theta_dot_model(model, rows)
    n = target.states.shape[0] - 1
    basis, seed = target_knots(target, settings.knot_spacing_frames)
    # What the hand does with the knots' commands (`basis`): the commands themselves, or with
    # a servo model (model.hand_from = encoders) its response; the rollout, the hand's
    # tracking and the workspace terms see the hand's motion, the effort, step and box the
    # commands. The seed is then the knots whose response is the demonstrated hand motion.
    hand_basis = basis if model.servo is None else hand_motion(model.servo, basis)
    if model.servo is not None:
        seed = np.linalg.lstsq(hand_basis, target.accel, rcond=None)[0]
    start = np.asarray(start, dtype=float)
    limit = settings.hand_limit
    ws = np.sqrt(settings.workspace_weight)
    reward = settings.reward
    root_state, root_transition = np.sqrt(reward.state), np.sqrt(reward.transition)
    stepping = (settings.step_weight > 0 and last_accel is not None
                and np.shape(last_accel) == (n,))
    if stepping:
        last = np.asarray(last_accel, dtype=float)
        step_scale = np.sqrt(settings.step_weight)
    hand_sens = hand_sensitivities(hand_basis)
    # The catch's hand positions are linear in the transition's (x, x_dot), so in the knots.
    catch = np.array(settings.catch_response, dtype=float).reshape(-1, 2)
    catch_jacobian = catch @ hand_sens[-1]

    def evaluate(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """All residuals and the Jacobian of those not affine in q (in order)."""
        accel = basis @ q
        run = rollout(predict, start, hand_basis @ q, hand_basis)
        states, sens = run.states, run.sensitivities
        stop, d_stop = stopping_point(states[1:], settings.braking_accel)
        excess = np.abs(stop) - limit
        beyond = excess > 0
        reach = catch @ states[-1, 2:]
        reach_excess = np.abs(reach) - limit
        reach_beyond = reach_excess > 0
        support, jac_support = support_residuals(run, settings.support)
        residuals = [reward.residuals(states, accel, target.states),
                     ws * np.where(beyond, excess, 0.0),
                     ws * np.where(reach_beyond, reach_excess, 0.0), support]
        if stepping:
            residuals.append(step_scale * (accel - last))
        jac_stop = sens[1:, 2] + d_stop[:, None] * sens[1:, 3]
        jacobian = np.vstack([(sens[1:, :2] * root_state[:2, None]).reshape(-1, q.size),
                              sens[-1, :2] * root_transition[:2, None],
                              ws * (beyond * np.sign(stop))[:, None] * jac_stop,
                              ws * (reach_beyond * np.sign(reach))[:, None] * catch_jacobian,
                              jac_support])
        return np.concatenate(residuals), jacobian

    affine_rows = [(hand_sens[1:] * root_state[2:, None]).reshape(-1, seed.size),
                   hand_sens[-1] * root_transition[2:, None], basis * np.sqrt(reward.control)]
    if stepping:
        affine_rows.append(step_scale * basis)
    affine_jacobian = np.vstack(affine_rows)
    affine_gram = affine_jacobian.T @ affine_jacobian

    @functools.cache
    def split(size: int) -> tuple[np.ndarray, np.ndarray]:
        """Indices of the affine residuals and of the others, among all `size` of them."""
        affine = np.zeros(size, dtype=bool)
        affine[: 4 * (n + 1)].reshape(n + 1, 4)[:, 2:] = True  # the hand's tracking
        affine[4 * (n + 1): 5 * n + 4] = True  # the effort
        if stepping:
            affine[-n:] = True
        return np.flatnonzero(affine), np.flatnonzero(~affine)

    def residuals_and_jacobian(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """All residuals at q and their whole Jacobian."""
        residuals, jacobian_varying = evaluate(q)
        fixed, varying = split(residuals.size)
        jacobian = np.empty((residuals.size, q.size))
        jacobian[fixed], jacobian[varying] = affine_jacobian, jacobian_varying
        return residuals, jacobian

    def system(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The least squares at q compressed to K + 1 rows, for the solver."""
        # The Cholesky factor R of the Gram matrix [J r]^T [J r] is the QR factor of [J r]
        # (`compressed`), from the constant J_a^T J_a and one product with the other rows.
        residuals, jacobian_varying = evaluate(q)
        fixed, varying = split(residuals.size)
        rows = np.column_stack([jacobian_varying, residuals[varying]])
        gram = rows.T @ rows
        cross = affine_jacobian.T @ residuals[fixed]
        gram[:-1, :-1] += affine_gram
        gram[:-1, -1] += cross
        gram[-1, :-1] += cross
        gram[-1, -1] += residuals[fixed] @ residuals[fixed]
        try:
            factor = np.linalg.cholesky(gram).T
        except np.linalg.LinAlgError:  # [J r] numerically rank-deficient: the QR copes
            return compressed(*residuals_and_jacobian(q))
        return factor[:, -1], factor[:, :-1]

    return PlanProblem(predict=predict, start=start, basis=basis, hand_basis=hand_basis, seed=seed,
                       bound=settings.accel_limit, residuals_and_jacobian=residuals_and_jacobian,
                       system=system)
