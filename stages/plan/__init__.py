"""Stage `plan`: trajectory optimisation of the hand motion on the learned model (§6.1).

The hand acceleration is a cubic spline through knots (scipy); the cost is Eq. 6, the
deviation of a rollout of the learned model from the (adjusted) demonstration plus effort; the
knots start from the demonstrated hand motion and are adjusted by a gradient-based least-squares
method (scipy.optimize.least_squares, trust-region Gauss-Newton/Levenberg-Marquardt) with the
exact Jacobian from forward sensitivities through the rollout, the system compressed to one row
per knot (plus one) first. Trial 1 imitates instead.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from scipy.interpolate import CubicHermiteSpline, make_interp_spline
from scipy.linalg.lapack import dtbtrs
from scipy.optimize import least_squares
from threadpoolctl import ThreadpoolController

from stages.task import Eq6Weights, in_capture_region
from stages.vocabulary import (
    FRAME_DT,
    GRAVITY,
    SLOWEST_C,
    Demonstration,
    Plan,
    Target,
    TaskModel,
)

# One step of a learned model at (state (4,), u): theta_dot[k+1] and its gradient with respect
# to (theta, theta_dot, x, x_dot, u), then the data support there and its gradient (None for a
# parametric model, which is trusted everywhere).
StepPrediction = tuple[float, np.ndarray, float | None, np.ndarray | None]
ThetaDotModel = Callable[[np.ndarray, float], StepPrediction]


@dataclass(frozen=True)
class DataSupport:
    """The planner's data-support term (§7's open question; conf/planner `support`).

    The support S of a model query is its total kernel weight relative to the median over
    the stored points themselves (1: as much data around it as around a typical stored
    point). Each planned frame with S below `min_relative` pays
    `weight * log(min_relative / S)^2`, which keeps the plan where the nonparametric model
    has data. `weight` 0 turns it off.
    """

    weight: float
    min_relative: float


@dataclass(frozen=True)
class PlannerSettings:
    """Weights and limits of the optimisation (see conf/planner)."""

    knot_spacing_frames: int
    reward: Eq6Weights
    workspace_m: float
    workspace_margin_m: float
    workspace_weight: float
    accel_limit: float
    braking_accel: float
    max_iterations: int
    capture_angle: float
    capture_velocity: float
    support: DataSupport = DataSupport(weight=0.0, min_relative=0.5)
    # Trust region on the step from the last executed hand motion: weight on (u - u_last)^2
    # per frame (0: off), so that the plan stays where the last trial gave the model data.
    step_weight: float = 0.0
    # Where the balance controller's catch takes the hand handed over at the transition:
    # per frame of the catch, the hand's position for a unit hand offset and a unit hand
    # velocity (`stages.fit.catch_hand_response`); empty: not considered.
    catch_response: tuple[tuple[float, float], ...] = ()

    @property
    def hand_limit(self) -> float:
        """How far out the plan keeps the hand, and the catch: the workspace less its margin."""
        return self.workspace_m - self.workspace_margin_m


def hand_motion(servo: list[float], commands: np.ndarray) -> np.ndarray:
    """The hand's accelerations for commands (per frame, along axis 0) through a servo model.

    Beyond the paper: Eq. 1 fitted with the commanded acceleration cannot represent the
    servo's lag (measured on drawn plants with 0.031-0.040 s of actuator lag: every plan
    undershot, the Δθ search short of the energy by trial 8); with model.hand_from = encoders
    the model is fitted on the hand's own accelerations and the plan drives them through
    the servo identified on the trials (`stages.fit.fit_servo`): on two of those plants trial
    2 succeeds, over 50 drawn plants 43 succeed instead of 39 (README, Robustness).
    """
    from scipy.signal import lfilter  # here: scipy.signal takes 0.3 s to import, most plans none

    p1, p2, b0, b1 = servo
    return lfilter([b0, b1], [1.0, -p1, -p2], commands, axis=0)


def eq1_theta_dot(model: TaskModel) -> ThetaDotModel:
    """Eq. 1 as a one-step predictor of theta_dot with its exact derivatives.

    The angle terms are evaluated where the model was fitted (see `stages.fit.model_angle`).
    """
    a1, a2 = model.alpha1, model.alpha2
    lead = 0.5 * FRAME_DT if model.angle_at == "mid_frame" else 0.0

    def predict(state: tuple[float, ...], u: float) -> StepPrediction:
        theta_dot = state[1]
        theta = state[0] + lead * theta_dot
        s, c = math.sin(theta), math.cos(theta)
        value = (1 - a1) * theta_dot + a2 * (s + u * c / GRAVITY)
        d_theta = a2 * (c - u * s / GRAVITY)
        return value, (d_theta, 1 - a1 + lead * d_theta, 0.0, 0.0, a2 * c / GRAVITY), None, None

    return predict


def lwr_theta_dot(model: TaskModel, rows: np.ndarray) -> ThetaDotModel:
    """The nonparametric model as a one-step predictor: theta_dot plus the LWR change (§4).

    Its support is relative to the median support of the stored points (see `DataSupport`).
    """
    from stages.fit import local_model  # here: stages.fit imports scikit-learn, Eq. 1 needs none

    estimator = local_model(model, rows)
    typical = float(np.median(estimator.local_fit(estimator.X_).support))
    query = np.empty((1, 5))

    def predict(state: np.ndarray, u: float) -> StepPrediction:
        query[0, :4], query[0, 4] = state, u
        fit = estimator.local_fit(query)
        grad = fit.gradient[0].copy()
        grad[1] += 1.0
        return (state[1] + fit.value[0], grad, float(fit.support[0]) / typical,
                fit.support_gradient[0] / typical)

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
    parameters at once by LAPACK's triangular banded solve (dtbtrs; scipy's solve_banded
    factorises the band first and took 4 times as long) instead of a matrix product per frame.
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


def support_residuals(run: Rollout, support: DataSupport) -> tuple[np.ndarray, np.ndarray]:
    """The data-support term's residuals sqrt(weight) log(min_relative / S) where S is short.

    A floor of 1e-3 min_relative on S bounds the penalty of a query with no data at all.
    """
    n_params = run.sensitivities.shape[2] if run.sensitivities is not None else 0
    if support.weight <= 0 or run.support is None:
        return np.empty(0), np.empty((0, n_params))
    floor = 1e-3 * support.min_relative
    s = np.maximum(run.support, floor)
    short = run.support < support.min_relative
    scale = np.sqrt(support.weight)
    residuals = scale * np.where(short, np.log(support.min_relative / s), 0.0)
    active = short & (run.support > floor)
    jacobian = -scale * (active / s)[:, None] * run.support_jacobian
    return residuals, jacobian


def final_swing_start(theta: np.ndarray) -> int:
    """Frame of the last turning point of the demonstrated angle: the start of the final swing."""
    velocity = np.diff(theta)
    turns = np.flatnonzero(np.sign(velocity[1:]) != np.sign(velocity[:-1]))
    return int(turns[-1] + 1) if turns.size else 0


def paced_swing(demo: Demonstration, c: float) -> tuple[np.ndarray, np.ndarray]:
    """The demonstrated swing-up traversed at the pace 1 + c t / T (§6.3): states and accelerations.

    The paper multiplies the demonstrated pendulum velocity at time t by 1 + c t / T (T the
    swing-up's length). Scaling the velocities alone, or integrating the scaled velocities into
    new angles, asks for states no swing can have: the angle runs past upright while the
    velocity there grows by 1 + c (measured on the two-pump demonstration at c = 0.1: the plan's
    best compromise ended with half the demonstrated velocity, lower than at c = 0). Here the
    demonstrated path is kept and the clock along it changes: the target at time t is the
    demonstration at tau(t) = t + c t^2 / (2 T), so every velocity, the pendulum's and the hand's,
    is the demonstrated one times tau'(t) = 1 + c t / T, and the swing-up ends in the
    demonstrated transition state, earlier (c > 0, with more energy) or later (c < 0, less). The
    pace is exact and the swing-up ends on the frame nearest to tau = T, up to half a frame
    short of the transition or past it (into the demonstrator's recorded catch), so the target
    moves with c continuously between changes of horizon. (A pace rounded to end exactly on a
    frame made c a step function: on the drag robot, seed 3, c = 0.52-0.56 gave one target,
    which undershot, and 0.565-0.60 another, which overshot; the search could not succeed.)
    Angles and positions between the samples follow cubic Hermite splines through the
    demonstrated velocities; the hand's acceleration is the demonstrated one times tau'^2 plus
    its velocity times tau''.
    """
    if not c:
        return demo.swing_states.copy(), demo.swing_accel.copy()
    if c <= SLOWEST_C:
        raise ValueError(f"c = {c:g}: expected more than {SLOWEST_C:g} (at that pace the "
                         "pendulum stops before the end of the demonstrated swing-up)")
    n, h = demo.transition, FRAME_DT
    big_t = n * h
    curvature = 0.5 * c / big_t  # tau(t) = t + curvature t^2
    # The pace reaches the end of the demonstration, tau = T, after T (sqrt(1 + 2c) - 1) / c.
    frames = min(max(round(n * (math.sqrt(1.0 + 2.0 * c) - 1.0) / c), 1), 2 * n - 1)

    def clock(times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Demonstration time tau and the pace tau' at `times`."""
        return times + curvature * times * times, 1.0 + 2.0 * curvature * times

    t = np.arange(frames + 1) * h
    tau, pace = clock(t)
    # the whole recording: past the transition it is the demonstrator's own continuation
    recorded = demo.states
    demo_t = np.arange(recorded.shape[0]) * h
    theta = CubicHermiteSpline(demo_t, recorded[:, 0], recorded[:, 1])
    x = CubicHermiteSpline(demo_t, recorded[:, 2], recorded[:, 3])
    states = np.column_stack([theta(tau), theta(tau, 1) * pace, x(tau), x(tau, 1) * pace])
    mid = t[:-1] + 0.5 * h
    tau_mid, pace_mid = clock(mid)
    demo_accel = np.interp(tau_mid, demo_t[:-1] + 0.5 * h, demo.accel[: demo_t.size - 1])
    accel = demo_accel * pace_mid**2 + x(tau_mid, 1) * 2.0 * curvature
    return states, accel


def adjusted_target(demo: Demonstration, delta_theta: float = 0.0, c: float = 0.0,
                    terminal_velocity: float = 0.0) -> Target:
    """The desired swing-up after direct task-level adjustments (§6.3).

    `delta_theta` shifts the desired pendulum angle at the planned transition and
    `terminal_velocity` its desired angular velocity there ("schemes which adjust the desired
    terminal velocity"), each ramped in over the whole final swing (not the last few frames,
    where the tracking cost would swamp it), in the direction of the final swing: positive asks
    for more energy. `c` changes the pace along the demonstration so that its velocities scale
    by 1 + c t / T (see `paced_swing`).
    """
    states, accel = paced_swing(demo, c)
    if delta_theta or terminal_velocity:
        n = states.shape[0] - 1
        start = final_swing_start(states[:, 0])
        ramp = np.clip((np.arange(n + 1) - start) / max(n - start, 1), 0.0, 1.0)
        along = np.sign(states[-1, 1] or 1.0) * ramp
        states[:, 0] += delta_theta * along
        states[:, 1] += terminal_velocity * along
    return Target(states=states, accel=accel, delta_theta=float(delta_theta), c=float(c),
                  terminal_velocity=float(terminal_velocity))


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


def target_knots(target: Target, spacing: int) -> tuple[np.ndarray, np.ndarray]:
    """The knot basis over the target's horizon and the target's hand motion as knots (§6.1).

    The knots are the least-squares fit of the spline to the demonstrated (adjusted)
    accelerations: the seed the planner refines.
    """
    _, basis = knot_basis(target.states.shape[0] - 1, spacing)
    return basis, np.linalg.lstsq(basis, target.accel, rcond=None)[0]


def stopping_point(states: np.ndarray, braking_accel: float) -> tuple[np.ndarray, np.ndarray]:
    """Where the hand would stop braking at `braking_accel` from each state, and d/d x_dot.

    x + x_dot |x_dot| / (2 a). The plan keeps this point, not only the hand, inside the
    workspace: at the transition the balance controller takes over a moving hand, and a hand
    planned to arrive near the limit at speed runs into it (measured: nonparametric plans ended
    0.45 m out at 2-3 m/s, which no controller within the acceleration limit can stop).
    """
    x, x_dot = states[:, 2], states[:, 3]
    return x + x_dot * np.abs(x_dot) / (2 * braking_accel), np.abs(x_dot) / braking_accel


@functools.cache
def _blas_threads() -> ThreadpoolController:
    """The process's BLAS thread pools (found once: a lookup costs about 0.4 ms)."""
    return ThreadpoolController()


def compressed(residuals: np.ndarray, jacobian: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The least-squares system (r, J) reduced to K + 1 rows by a QR factorisation of [J r].

    [J r] = Q R gives residuals R[:, K] and Jacobian R[:, :K] with the same squared sum,
    J^T r, J^T J and column norms as (r, J): a trust-region solver's Gauss-Newton model and
    steps are the same (to rounding), but its SVD is of a (K + 1) x K matrix.
    """
    factor = np.linalg.qr(np.column_stack([jacobian, residuals]), mode="r")
    return factor[:, -1], factor[:, :-1]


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
        key = q.tobytes()
        if key not in cache:
            cache.clear()
            cache[key] = system(q)
        return cache[key]

    def residuals(q: np.ndarray) -> np.ndarray:
        return evaluate(q)[0]

    def jacobian(q: np.ndarray) -> np.ndarray:
        return evaluate(q)[1]

    # x_scale 1, a trust region of the same size for every knot: the knots are one quantity
    # (the hand's acceleration, one bound). Scaling by the Jacobian's columns (Moré's "jac")
    # shrinks the steps of the knots with large columns, on a long horizon the early ones,
    # whose effect accumulates over all later frames: 36 evaluations instead of 22 at 300
    # frames, 19 instead of 16 for the nonparametric plan, about the same at 47-77 frames.
    # ftol 1e-6 (scipy: 1e-8): the last evaluations changed the cost by less than that
    # relative amount (measured: 2e-7 on the two-pump problem, 1e-8 on the others; the hand
    # acceleration by at most 0.011 m/s^2), and cost 5 of 49 on the two-pump problem.
    options = {"jac": jacobian, "x_scale": 1.0, "ftol": 1e-6}
    start, evaluations = np.clip(knots0, -bound, bound), 0
    if unbounded_first:
        # MINPACK iterates in compiled code: on the two-pump problem (0.2 ms per evaluation)
        # trf's own Python, about 0.19 ms per iteration, was as much again (measured: 17.5 ms
        # with trf alone, 10.0 ms with "lm", 42 evaluations against 44, the same optimum).
        free = least_squares(residuals, start, method="lm", max_nfev=max_iterations, **options)
        evaluations = int(free.nfev)
        if np.all(np.abs(free.x) <= bound):
            return free.x, float(2 * free.cost), evaluations
        start = np.clip(free.x, -bound, bound)
    # Whatever the first pass used comes out of the same budget of evaluations.
    result = least_squares(residuals, start, bounds=(-bound, bound), method="trf",
                           max_nfev=max(max_iterations - evaluations, 1), **options)
    return result.x, float(2 * result.cost), evaluations + int(result.nfev)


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


def catch_exceeded(problem: PlanProblem, knots: np.ndarray, settings: PlannerSettings) -> bool:
    """Whether the balance controller's catch of the hand these knots hand over
    (`settings.catch_response`) leaves the workspace less its margin."""
    if not settings.catch_response:
        return False
    hand = rollout(problem.predict, problem.start, problem.hand_basis @ knots).states[-1, 2:]
    reach = np.array(settings.catch_response) @ hand
    return bool(np.abs(reach).max() > settings.hand_limit)


def plan_swing_up(
    model: TaskModel, target: Target, start: np.ndarray, settings: PlannerSettings,
    rows: np.ndarray | None = None, last_accel: np.ndarray | None = None,
) -> Plan:
    """Stage `plan`: the locally optimal hand trajectory on `model`, seeded with the demo.

    The seed is the target's demonstrated hand motion (`Target.accel`).

    `rows` is the training database a nonparametric model answers its queries from;
    `last_accel` the hand motion of the last trial, for the step trust region.
    """
    # One BLAS thread: the planner's factorisations and products are of small or tall, thin
    # matrices, which threads do not speed up, and with 2 threads per process on 2 busy cores
    # (a sweep's 2 workers) each took 20-100 times longer (measured: an SVD of 1804 x 51, 5 ms
    # single-threaded, 0.48 s with 2; a whole 300-frame plan on a loaded machine took
    # 280-310 ms with only the solver limited, 87 ms with all of it).
    with _blas_threads().limit(limits=1, user_api="blas"):
        # The catch term (`catch_response`) only once the plan without it would run the catch
        # out of the workspace: a minimum without it that keeps the catch inside is one with it
        # (the term is zero there), and the stiff term met on the way held the solver along its
        # boundary (measured: the nonparametric plan's first steps took the catch to 0.77 m,
        # then 42 evaluations and 146 ms instead of 14 and 49 ms, the same optimum).
        problem = plan_problem(model, target, start, replace(settings, catch_response=()),
                               rows, last_accel)
        # Unbounded first only for Eq. 1, which holds everywhere: MINPACK's first trust region
        # is 100 times the knots' size, and sent the nonparametric plan's queries far from the
        # data (measured: 49 evaluations and 203 ms instead of 14 and 59 ms, the same optimum).
        unbounded_first = model.kind == "parametric"
        knots, cost, iterations = optimise_knots(problem.system, problem.seed,
                                                 settings.accel_limit, settings.max_iterations,
                                                 unbounded_first=unbounded_first)
        if catch_exceeded(problem, knots, settings):
            problem = plan_problem(model, target, start, settings, rows, last_accel)
            knots, cost, more = optimise_knots(
                problem.system, knots, settings.accel_limit,
                max(settings.max_iterations - iterations, 1), unbounded_first=unbounded_first)
            iterations += more
        # The knots are bounded, the cubic spline between them can overshoot: never plan
        # beyond it.
        accel = np.clip(problem.basis @ knots, -settings.accel_limit, settings.accel_limit)
        hand = accel if model.servo is None else hand_motion(model.servo, accel)
        states = rollout(problem.predict, problem.start, hand).states
    return Plan(
        kind="planned", accel=accel, states=states, target=target, knots=knots, cost=cost,
        iterations=iterations,
        reaches_capture=bool(in_capture_region(states[-1], settings.capture_angle,
                                               settings.capture_velocity)),
    )


def imitation_plan(target: Target) -> Plan:
    """Trial 1 (§3): follow the demonstrated hand motion; the 'plan' is the demonstration."""
    return Plan(
        kind="imitation", accel=target.accel.copy(), states=target.states.copy(),
        target=target, knots=np.empty(0), cost=float("nan"), iterations=0,
        reaches_capture=True,
    )
