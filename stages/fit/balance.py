"""The balance policy (§5): Eq. 3 fitted to balancing data and its Eq. 5 LQR gain.

A local linear model of the Eq. 3 form is fitted to balancing data; its LQR gain from
`control.dlqr` with the Eq. 4 weights gives the Eq. 5 policy.
"""

from __future__ import annotations

import control
import numpy as np

from stages.fit.balance_design import BalanceDesign
from stages.fit.closed_loop import balance_system
from stages.fit.regression import linear_coefficients
from stages.vocabulary import BalanceData, BalancePolicy

# Eq. 3's features (theta, theta_dot, x, x_dot, x_ddot) a pendulum on a moving hand has: it
# feels the hand only through its acceleration, not its position or velocity.
PENDULUM_TERMS = [0, 1, 4]


def balance_gain(coefficients: np.ndarray, q: list[float], r: float,
                 servo: np.ndarray | None = None) -> np.ndarray:
    """Eq. 5: the LQR gain K (u = -K x) for the Eq. 3 model and Eq. 4 weights (control.dlqr).

    With a servo model the gain has three more entries, on a[k-1], a[k-2], u[k-1] (unweighted).
    """
    a, b = balance_system(np.asarray(coefficients, dtype=float), servo=servo)
    weights = np.diag([*q, 0.0, 0.0, 0.0][: a.shape[0]])
    gain, _, _ = control.dlqr(a, b, weights, np.array([[r]]))
    return np.asarray(gain).ravel()


def fit_eq3(data: BalanceData, hand_state_terms: bool) -> np.ndarray:
    """Eq. 3's coefficients by linear regression on balancing data.

    Without `hand_state_terms` the x and x_dot coefficients are held at zero and the other
    three fitted alone: a balancing hand's velocity follows the pendulum's (correlation about
    0.9 in the synthetic human's data), so the regression cannot tell them apart and credits
    the hand's state with part of the pendulum's own motion, a model on which the LQR lets
    the real hand drift (docs/models.md, "A catch that holds a push").
    """
    features = np.column_stack([data.states[:-1], data.accel[:-1]])
    targets = data.states[1:, 1]
    if hand_state_terms:
        return linear_coefficients(features, targets)
    coefficients = np.zeros(features.shape[1])
    coefficients[PENDULUM_TERMS] = linear_coefficients(features[:, PENDULUM_TERMS], targets)
    return coefficients


def fit_balance(data: BalanceData, design: BalanceDesign,
                servo: np.ndarray | None = None) -> BalancePolicy:
    """§5: Eq. 3 fitted to balancing data by linear regression, and its Eq. 5 policy.

    The policy is designed for the robot's servo (`stages.fit.fit_servo`; None: a hand that
    does what it is told), with the design's hold gain if it has hold weights.
    """
    coefficients = fit_eq3(data, design.hand_state_terms)
    hold = (None if design.hold_q is None
            else balance_gain(coefficients, design.hold_q, design.r, servo))
    return BalancePolicy(coefficients=coefficients,
                         gain=balance_gain(coefficients, design.q, design.r, servo), servo=servo,
                         hold_gain=hold, hold_after_frames=design.hold_after_frames)
