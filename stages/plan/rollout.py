"""Rollouts of a one-step predictor and their forward sensitivities to the plan's parameters."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg.lapack import dtbtrs

from stages.plan.predictors import ThetaDotModel
from stages.vocabulary import FRAME_DT


@dataclass(frozen=True)
class Rollout:
    """A model rollout: states 0..N, and with a parameter Jacobian their sensitivities.

    `support` is the data support of each step's query (None for a parametric model) and
    `support_jacobian` its derivative with respect to the parameters.
    """

    states: np.ndarray  # (N+1, 4)
    sensitivities: np.ndarray | None  # (N+1, 4, P)
    support: np.ndarray | None  # (N,)
    support_jacobian: np.ndarray | None  # (N, P)


def rollout(predict: ThetaDotModel, start: np.ndarray, accel: np.ndarray,
            accel_jacobian: np.ndarray | None = None) -> Rollout:
    """States 0..N under accelerations 0..N-1 and, optionally, d states / d parameters.

    The model gives theta_dot[k+1]; theta follows by the trapezoidal rule (velocities are
    estimated at the sample instants) and the hand moves with constant acceleration per frame.
    `accel_jacobian` (N, P) is d u / d parameters; the sensitivities are the forward ones of
    the rollout (see `sensitivities`). The loop itself runs on plain floats: it is sequential,
    and numpy's per-call overhead on 4-vectors cost more than the arithmetic.
    """
    n = accel.size
    h = FRAME_DT
    states = [tuple(float(v) for v in start)]
    grads = np.empty((n, 5))
    support = support_grads = None
    theta, theta_dot, x, x_dot = states[0]
    for k, u in enumerate(accel.tolist()):
        theta_dot_next, grads[k], weight, weight_grad = predict((theta, theta_dot, x, x_dot), u)
        theta, theta_dot, x, x_dot = (theta + 0.5 * h * (theta_dot + theta_dot_next),
                                      theta_dot_next, x + h * x_dot + 0.5 * h * h * u,
                                      x_dot + h * u)
        states.append((theta, theta_dot, x, x_dot))
        if weight is not None:
            if support is None:
                support, support_grads = np.empty(n), np.empty((n, 5))
            support[k], support_grads[k] = weight, weight_grad
    if accel_jacobian is None:
        return Rollout(np.array(states), None, support, None)
    sens = sensitivities(grads, accel_jacobian)
    support_jac = None
    if support is not None:
        support_jac = (np.einsum("kd,kdp->kp", support_grads[:, :4], sens[:-1])
                       + support_grads[:, 4:] * accel_jacobian)
    return Rollout(np.array(states), sens, support, support_jac)


def hand_sensitivities(accel_jacobian: np.ndarray) -> np.ndarray:
    """d (x, x_dot)[0..N] / d parameters (N+1, 2, P): sums of the accelerations' Jacobian.

    The hand moves with constant acceleration per frame whatever the pendulum does, so these
    do not depend on the model or on where the rollout is.
    """
    n, p = accel_jacobian.shape
    h = FRAME_DT
    hand = np.zeros((n + 1, 2, p))
    hand[1:, 1] = h * np.cumsum(accel_jacobian, axis=0)
    hand[1:, 0] = np.cumsum(h * hand[:-1, 1] + 0.5 * h * h * accel_jacobian, axis=0)
    return hand


def sensitivities(grads: np.ndarray, accel_jacobian: np.ndarray) -> np.ndarray:
    """d states[0..N] / d parameters (N+1, 4, P) of a rollout, from the model's gradients.

    The hand's rows are sums of the accelerations' Jacobian. The pendulum's obey the rollout's
    linearisation, theta_dot'[k+1] = g . (theta', theta_dot', x', x_dot')[k] + g_u u'[k] and
    theta'[k+1] = theta'[k] + h/2 (theta_dot'[k] + theta_dot'[k+1]): a unit lower-triangular
    banded linear system in (theta_dot'[1], theta'[1], theta_dot'[2], ...), solved for all
    parameters at once by LAPACK's triangular banded solve (dtbtrs: scipy's solve_banded would
    factorise the band first) instead of a matrix product per frame.
    """
    n, p = accel_jacobian.shape
    h = FRAME_DT
    sens = np.zeros((n + 1, 4, p))
    sens[:, 2:] = hand_sensitivities(accel_jacobian)
    rhs = np.zeros((2 * n, p))
    rhs[0::2] = (grads[:, 2:3] * sens[:-1, 2] + grads[:, 3:4] * sens[:-1, 3]
                 + grads[:, 4:5] * accel_jacobian)
    # Banded storage of the lower-triangular matrix: band[i - j, j] = A[i, j] (its unit
    # diagonal, row 0, is not read).
    band = np.zeros((4, 2 * n))
    band[1, 0::2] = -0.5 * h  # theta[k+1] on theta_dot[k+1]
    band[1, 1:-1:2] = -grads[1:, 0]  # theta_dot[k+1] on theta[k]
    band[2, 0:-2:2] = -grads[1:, 1]  # theta_dot[k+1] on theta_dot[k]
    band[2, 1:-1:2] = -1.0  # theta[k+1] on theta[k]
    band[3, 0:-2:2] = -0.5 * h  # theta[k+1] on theta_dot[k]
    solved, info = dtbtrs(band, rhs, uplo="L", diag="U")
    if info:
        raise np.linalg.LinAlgError(f"dtbtrs failed (info {info})")
    sens[1:, 1] = solved[0::2]
    sens[1:, 0] = solved[1::2]
    return sens
