"""The balance policy (§5): Eq. 3 fitted to balancing data and its Eq. 5 LQR gain.

A local linear model of the Eq. 3 form is fitted to balancing data; its LQR gain from
`control.dlqr` with the Eq. 4 weights gives the Eq. 5 policy.
"""

from __future__ import annotations

import control
import numpy as np

from stages.fit.closed_loop import balance_system
from stages.fit.regression import linear_coefficients
from stages.vocabulary import BalanceData, BalancePolicy


def balance_gain(coefficients: np.ndarray, q: list[float], r: float,
                 servo: np.ndarray | None = None) -> np.ndarray:
    """Eq. 5: the LQR gain K (u = -K x) for the Eq. 3 model and Eq. 4 weights (control.dlqr).

    With a servo model the gain has three more entries, on a[k-1], a[k-2], u[k-1] (unweighted).
    """
    a, b = balance_system(np.asarray(coefficients, dtype=float), servo=servo)
    weights = np.diag([*q, 0.0, 0.0, 0.0][: a.shape[0]])
    gain, _, _ = control.dlqr(a, b, weights, np.array([[r]]))
    return np.asarray(gain).ravel()


def fit_balance(data: BalanceData, q: list[float], r: float,
                servo: np.ndarray | None = None) -> BalancePolicy:
    """§5: Eq. 3 fitted to balancing data by linear regression, and its Eq. 5 policy.

    The policy is designed for the robot's servo (`stages.fit.fit_servo`; None: a hand that
    does what it is told).
    """
    features = np.column_stack([data.states[:-1], data.accel[:-1]])
    coefficients = linear_coefficients(features, data.states[1:, 1])
    return BalancePolicy(coefficients=coefficients, gain=balance_gain(coefficients, q, r, servo),
                         servo=servo)
