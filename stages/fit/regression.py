"""Linear regression without an intercept, shared by the Eq. 1 and Eq. 3 fits."""

from __future__ import annotations

import numpy as np


def linear_coefficients(features: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Linear regression without an intercept (scikit-learn's): the coefficients."""
    # Imported here: scikit-learn is slow to import, and entry points that only name the
    # stage's vocabulary (the DVC stages' argument checks) would pay for it.
    from sklearn.linear_model import LinearRegression

    return LinearRegression(fit_intercept=False).fit(features, targets).coef_.astype(float)
