"""Stage `plan`: trajectory optimisation of the hand motion on the learned model (§6.1).

The hand acceleration is a cubic spline through knots (scipy); the cost is Eq. 6, the
deviation of a rollout of the learned model from the (adjusted) demonstration plus effort; the
knots start from the demonstrated hand motion and are adjusted by a gradient-based least-squares
method (scipy.optimize.least_squares, trust-region Gauss-Newton/Levenberg-Marquardt) with the
exact Jacobian from forward sensitivities through the rollout. Trial 1 imitates instead.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import make_interp_spline
from scipy.optimize import least_squares

from pipeline.task import Eq6Weights, in_capture_region
from pipeline.vocabulary import FRAME_DT, GRAVITY, Demonstration, Plan, Target, TaskModel

# theta_dot[k+1] and its derivatives with respect to the state (4,) and u at frame k.
ThetaDotModel = Callable[[np.ndarray, float], tuple[float, np.ndarray, float]]


@dataclass(frozen=True)
class PlannerSettings:
    """Weights and limits of the optimisation (see conf/planner)."""

    knot_spacing_frames: int
    reward: Eq6Weights
    workspace_m: float
    workspace_margin_m: float
    workspace_weight: float
    accel_limit: float
    max_iterations: int
    capture_angle: float
    capture_velocity: float


def eq1_theta_dot(model: TaskModel) -> ThetaDotModel:
    """Eq. 1 as a one-step predictor of theta_dot with its exact derivatives.

    The angle terms are evaluated where the model was fitted (see `stages.fit.model_angle`).
    """
    a1, a2 = model.alpha1, model.alpha2
    lead = 0.5 * FRAME_DT if model.angle_at == "mid_frame" else 0.0

    def predict(state: np.ndarray, u: float) -> tuple[float, np.ndarray, float]:
        theta_dot = state[1]
        theta = state[0] + lead * theta_dot
        s, c = np.sin(theta), np.cos(theta)
        value = (1 - a1) * theta_dot + a2 * (s + u * c / GRAVITY)
        d_theta = a2 * (c - u * s / GRAVITY)
        grad = np.array([d_theta, 1 - a1 + lead * d_theta, 0.0, 0.0])
        return value, grad, a2 * c / GRAVITY

    return predict


def theta_dot_model(model: TaskModel) -> ThetaDotModel:
    """The one-step predictor of the given task model."""
    if model.kind == "parametric":
        return eq1_theta_dot(model)
    raise ValueError(f"unknown model kind {model.kind!r}")


def rollout(predict: ThetaDotModel, start: np.ndarray, accel: np.ndarray,
            accel_jacobian: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray | None]:
    """States 0..N under accelerations 0..N-1 and, optionally, d states / d parameters.

    The model gives theta_dot[k+1]; theta follows by the trapezoidal rule (velocities are
    estimated at the sample instants) and the hand moves with constant acceleration per frame.
    `accel_jacobian` (N, P) is d u / d parameters; the sensitivities are propagated forward.
    """
    n = accel.size
    states = np.empty((n + 1, 4))
    states[0] = start
    sens = None
    if accel_jacobian is not None:
        sens = np.zeros((n + 1, 4, accel_jacobian.shape[1]))
    h = FRAME_DT
    for k in range(n):
        s, u = states[k], accel[k]
        theta_dot_next, grad, du = predict(s, u)
        states[k + 1] = (
            s[0] + 0.5 * h * (s[1] + theta_dot_next),
            theta_dot_next,
            s[2] + h * s[3] + 0.5 * h * h * u,
            s[3] + h * u,
        )
        if sens is not None:
            a = np.zeros((4, 4))
            a[1] = grad
            a[0] = 0.5 * h * grad
            a[0, 0] += 1.0
            a[0, 1] += 0.5 * h
            a[2, 2], a[2, 3], a[3, 3] = 1.0, h, 1.0
            b = np.array([0.5 * h * du, du, 0.5 * h * h, h])
            sens[k + 1] = a @ sens[k] + np.outer(b, accel_jacobian[k])
    return states, sens


def final_swing_start(theta: np.ndarray) -> int:
    """Frame of the last turning point of the demonstrated angle: the start of the final swing."""
    velocity = np.diff(theta)
    turns = np.flatnonzero(np.sign(velocity[1:]) != np.sign(velocity[:-1]))
    return int(turns[-1] + 1) if turns.size else 0


def adjusted_target(demo: Demonstration, delta_theta: float, c: float) -> Target:
    """The desired swing-up after direct task-level adjustments (§6.3).

    `delta_theta` shifts the desired pendulum angle at the planned transition, ramped in over the
    whole final swing (not the last few frames, where the tracking cost would swamp it), in the
    direction of the final swing: positive asks for more energy. `c` scales the demonstrated
    pendulum velocity at time t by 1 + c t / T (T the swing-up's length) and re-derives the
    angle from it.
    """
    states = demo.swing_states.copy()
    n = states.shape[0] - 1
    t = np.arange(n + 1) * FRAME_DT
    if c:
        states[:, 1] *= 1.0 + c * t / t[-1]
        increments = 0.5 * FRAME_DT * (states[1:, 1] + states[:-1, 1])
        states[1:, 0] = states[0, 0] + np.cumsum(increments)
    if delta_theta:
        start = final_swing_start(states[:, 0])
        ramp = np.clip((np.arange(n + 1) - start) / max(n - start, 1), 0.0, 1.0)
        states[:, 0] += delta_theta * np.sign(states[-1, 1] or 1.0) * ramp
    return Target(states=states, delta_theta=float(delta_theta), c=float(c))


def knot_basis(n_frames: int, spacing: int) -> tuple[np.ndarray, np.ndarray]:
    """Knot frames and the (n_frames, n_knots) matrix mapping knot values to accelerations."""
    knots = np.unique(np.r_[np.arange(0, n_frames, spacing), n_frames - 1])
    if knots.size < 4:
        knots = np.unique(np.linspace(0, n_frames - 1, min(4, n_frames)).round().astype(int))
    degree = min(3, knots.size - 1)
    basis = make_interp_spline(knots * FRAME_DT, np.eye(knots.size), k=degree)(
        np.arange(n_frames) * FRAME_DT
    )
    return knots, basis


def optimise_knots(
    residuals_and_jacobian: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    knots0: np.ndarray,
    bound: float,
    max_iterations: int,
):
    """Least squares on the knots with an exact Jacobian: (knots, cost, iterations)."""
    cache: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}

    def evaluate(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        key = q.tobytes()
        if key not in cache:
            cache.clear()
            cache[key] = residuals_and_jacobian(q)
        return cache[key]

    result = least_squares(
        lambda q: evaluate(q)[0], np.clip(knots0, -bound, bound), jac=lambda q: evaluate(q)[1],
        bounds=(-bound, bound), method="trf", x_scale="jac", max_nfev=max_iterations,
    )
    return result.x, float(2 * result.cost), int(result.nfev)


def plan_swing_up(
    model: TaskModel, target: Target, demo: Demonstration, start: np.ndarray,
    settings: PlannerSettings,
) -> Plan:
    """Stage `plan`: the locally optimal hand trajectory on `model`, seeded with the demo."""
    predict = theta_dot_model(model)
    n = target.states.shape[0] - 1
    _, basis = knot_basis(n, settings.knot_spacing_frames)
    seed = np.linalg.lstsq(basis, demo.swing_accel, rcond=None)[0]
    limit = settings.workspace_m - settings.workspace_margin_m
    ws = np.sqrt(settings.workspace_weight)

    def residuals_and_jacobian(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        accel = basis @ q
        states, sens = rollout(predict, start, accel, basis)
        reward = settings.reward
        tracked = reward.residuals(states, accel, target.states)
        excess = np.abs(states[1:, 2]) - limit
        beyond = excess > 0
        workspace = ws * np.where(beyond, excess, 0.0)
        jac_states = sens[1:] * np.sqrt(reward.state)[None, :, None]
        jac_terminal = sens[-1] * np.sqrt(reward.transition)[:, None]
        jac_effort = basis * np.sqrt(reward.control)
        jac_workspace = ws * (beyond * np.sign(states[1:, 2]))[:, None] * sens[1:, 2]
        residuals = np.concatenate([tracked, workspace])
        jacobian = np.vstack([jac_states.reshape(-1, q.size), jac_terminal, jac_effort,
                              jac_workspace])
        return residuals, jacobian

    knots, cost, iterations = optimise_knots(residuals_and_jacobian, seed,
                                             settings.accel_limit, settings.max_iterations)
    # The knots are bounded, the cubic spline between them can overshoot: never plan beyond it.
    accel = np.clip(basis @ knots, -settings.accel_limit, settings.accel_limit)
    states, _ = rollout(predict, start, accel)
    return Plan(
        kind="planned", accel=accel, states=states, target=target, knots=knots, cost=cost,
        iterations=iterations,
        reaches_capture=bool(in_capture_region(states[-1], settings.capture_angle,
                                               settings.capture_velocity)),
    )


def imitation_plan(demo: Demonstration, target: Target) -> Plan:
    """Trial 1 (§3): follow the demonstrated hand motion; the 'plan' is the demonstration."""
    return Plan(
        kind="imitation", accel=demo.swing_accel.copy(), states=target.states.copy(),
        target=target, knots=np.empty(0), cost=float("nan"), iterations=0,
        reaches_capture=True,
    )
