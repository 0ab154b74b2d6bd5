"""Linear regression without an intercept, shared by the Eq. 1 and Eq. 3 fits."""

from __future__ import annotations

import numpy as np
from scipy.linalg import lstsq

# Singular values below this (relative to the largest) are cut, as scikit-learn's
# LinearRegression does with its default `tol`.
RELATIVE_CUTOFF = 1e-6


def linear_coefficients(features: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Least squares without an intercept (LAPACK's gelsd through scipy): the coefficients.

    The computation of scikit-learn's `LinearRegression(fit_intercept=False)` on dense data,
    without importing scikit-learn (about a second) for a fit of a few coefficients.
    """
    coefficients = lstsq(np.asarray(features, dtype=float), np.asarray(targets, dtype=float),
                         cond=RELATIVE_CUTOFF)[0]
    return np.ravel(coefficients.T).astype(float)
