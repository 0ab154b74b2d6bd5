"""Least squares on the knots (§6.1): the trust-region solver and the compressed system."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.optimize import least_squares


def optimise_knots(
    system: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    knots0: np.ndarray,
    bound: float,
    max_iterations: int,
    unbounded_first: bool = False,
) -> tuple[np.ndarray, float, int]:
    """Least squares on the knots with an exact Jacobian (§6.1): (knots, cost, iterations).

    scipy's trust-region reflective method, the knots in their box; `system(q)` gives
    residuals and Jacobian (any system with the cost's squared sum, gradient and Gauss-Newton
    matrix, such as `PlanProblem.system`). With `unbounded_first`, MINPACK's
    Levenberg-Marquardt (scipy's "lm") first solves without the box: a minimum inside the box
    is one of the boxed problem too, and is returned; otherwise the boxed method goes on from
    it, clipped. `iterations` counts the evaluations of both, at most `max_iterations`
    (one more if the first pass used them all).
    """
    cache: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}

    def evaluate(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Residuals and Jacobian at q, computed once for the solver's two calls at q."""
        key = q.tobytes()
        if key not in cache:
            cache.clear()
            cache[key] = system(q)
        return cache[key]

    def residuals(q: np.ndarray) -> np.ndarray:
        """The residuals at q."""
        return evaluate(q)[0]

    def jacobian(q: np.ndarray) -> np.ndarray:
        """The Jacobian at q."""
        return evaluate(q)[1]

    # x_scale 1, a trust region of the same size for every knot: the knots are one quantity
    # (the hand's acceleration, one bound). Scaling by the Jacobian's columns (Moré's "jac")
    # would shrink the steps of the knots with large columns, on a long horizon the early ones,
    # whose effect accumulates over all later frames, and slow the solver down.
    # ftol 1e-6 (scipy: 1e-8): the evaluations that the tighter tolerance adds change the cost
    # by less than that relative amount and the hand acceleration by a negligible one.
    options = {"jac": jacobian, "x_scale": 1.0, "ftol": 1e-6}
    start, evaluations = np.clip(knots0, -bound, bound), 0
    if unbounded_first:
        # MINPACK iterates in compiled code: on a problem that evaluates fast, trf's own Python
        # per iteration costs as much as an evaluation, and "lm" reaches the same optimum.
        free = least_squares(residuals, start, method="lm", max_nfev=max_iterations, **options)
        evaluations = int(free.nfev)
        if np.all(np.abs(free.x) <= bound):
            return free.x, float(2 * free.cost), evaluations
        start = np.clip(free.x, -bound, bound)
    # Whatever the first pass used comes out of the same budget of evaluations.
    result = least_squares(residuals, start, bounds=(-bound, bound), method="trf",
                           max_nfev=max(max_iterations - evaluations, 1), **options)
    return result.x, float(2 * result.cost), evaluations + int(result.nfev)


def compressed(residuals: np.ndarray, jacobian: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The least-squares system (r, J) reduced to K + 1 rows by a QR factorisation of [J r].

    [J r] = Q R gives residuals R[:, K] and Jacobian R[:, :K] with the same squared sum,
    J^T r, J^T J and column norms as (r, J): a trust-region solver's Gauss-Newton model and
    steps are the same (to rounding), but its SVD is of a (K + 1) x K matrix.
    """
    factor = np.linalg.qr(np.column_stack([jacobian, residuals]), mode="r")
    return factor[:, -1], factor[:, :-1]
