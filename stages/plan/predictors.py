"""One-step predictors of theta_dot with exact derivatives: Eq. 1, or the LWR model (§4)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from stages.fit.nonparametric import local_model
from stages.vocabulary import FRAME_DT, GRAVITY, TaskModel

# One step of a learned model at (state (4,), u): theta_dot[k+1] and its gradient with respect
# to (theta, theta_dot, x, x_dot, u), then the data support there and its gradient (None for a
# parametric model, which is trusted everywhere).
StepPrediction = tuple[float, np.ndarray, float | None, np.ndarray | None]
ThetaDotModel = Callable[[np.ndarray, float], StepPrediction]


def eq1_theta_dot(model: TaskModel) -> ThetaDotModel:
    """Eq. 1 as a one-step predictor of theta_dot with its exact derivatives.

    The angle terms are evaluated where the model was fitted (see `stages.fit.model_angle`).
    """
    a1, a2 = model.alpha1, model.alpha2
    lead = 0.5 * FRAME_DT if model.angle_at == "mid_frame" else 0.0

    def predict(state: tuple[float, ...], u: float) -> StepPrediction:
        """Eq. 1's theta_dot[k+1] at (state, u) and its gradient; no data support."""
        theta_dot = state[1]
        theta = state[0] + lead * theta_dot
        s, c = math.sin(theta), math.cos(theta)
        value = (1 - a1) * theta_dot + a2 * (s + u * c / GRAVITY)
        d_theta = a2 * (c - u * s / GRAVITY)
        return value, (d_theta, 1 - a1 + lead * d_theta, 0.0, 0.0, a2 * c / GRAVITY), None, None

    return predict


def lwr_theta_dot(model: TaskModel, rows: np.ndarray) -> ThetaDotModel:
    """The nonparametric model as a one-step predictor: theta_dot plus the LWR change (§4).

    Its angle input is taken where the model was fitted (`stages.fit.lwr_data`); its support
    is relative to the median support of the stored points (see `DataSupport`).
    """
    estimator = local_model(model, rows)
    typical = float(np.median(estimator.local_fit(estimator.X_).support))
    lead = 0.5 * FRAME_DT if model.angle_at == "mid_frame" else 0.0
    query = np.empty((1, 5))

    def predict(state: np.ndarray, u: float) -> StepPrediction:
        """The LWR model's theta_dot[k+1] at (state, u), its gradient and relative support."""
        query[0, :4], query[0, 4] = state, u
        query[0, 0] += lead * state[1]
        fit = estimator.local_fit(query)
        # The angle input depends on theta_dot too (d input / d theta_dot = lead).
        grad = fit.gradient[0].copy()
        grad[1] += lead * grad[0] + 1.0
        support_grad = fit.support_gradient[0] / typical
        support_grad[1] += lead * support_grad[0]
        return state[1] + fit.value[0], grad, float(fit.support[0]) / typical, support_grad

    return predict


def theta_dot_model(model: TaskModel, rows: np.ndarray | None = None) -> ThetaDotModel:
    """The one-step predictor of the given task model (nonparametric: on its training rows)."""
    if model.kind == "parametric":
        return eq1_theta_dot(model)
    if model.kind == "nonparametric":
        if rows is None:
            raise ValueError("a nonparametric model needs its training rows to answer queries")
        return lwr_theta_dot(model, rows)
    raise ValueError(f"unknown model kind {model.kind!r}")
