"""Stage `fit`: learn the task model (§4) and the balance policy (§5).

Nonparametric (§4): locally weighted regression (`stages.fit.lwr`) predicting theta_dot[k+1]
from (theta, theta_dot, x, x_dot, x_ddot) without Eq. 1's structure, its bandwidths tuned by
cross-validation and then widened by the oversmoothing factor the planner needs (§7).
Parametric: Eq. 1,
    theta_dot[k+1] = (1 - a1) theta_dot[k] + a2 (sin theta[k] + u[k] cos theta[k] / g),
by linear regression on the swing-up segments of all robot trials so far, with the commanded
hand acceleration as u (so the model absorbs the robot's tracking errors, as the paper notes).
Balance: a local linear model of the Eq. 3 form fitted to balancing data; its LQR gain from
`control.dlqr` with the Eq. 4 weights gives the Eq. 5 policy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from stages.ingest import smooth
from stages.vocabulary import (
    FRAME_DT,
    GRAVITY,
    LWR_INPUTS,
    BalanceData,
    BalancePolicy,
    TaskModel,
    TrialRecord,
)

if TYPE_CHECKING:
    from stages.fit.lwr import BandwidthSearch, LocallyWeightedRegression

# scikit-learn (about 1 s to import) is imported where a model is fitted, not with the stage:
# every entry point that only names the stage's vocabulary (the DVC stages' argument checks,
# the planner's Eq. 1 model) would pay for it.

# Columns of a training row: the trial and frame k, the state and command at frame k, and
# theta, theta_dot at frame k+1.
ROW_COLUMNS = ("trial", "frame", "theta", "theta_dot", "x", "x_dot", "u", "theta_next",
               "theta_dot_next")
TRIAL, FRAME, THETA_K, THETA_DOT_K, U_K, THETA_NEXT, THETA_DOT_NEXT = 0, 1, 2, 3, 6, 7, 8


def training_rows(record: TrialRecord, trial: int, lam: float | None = 1e-6,
                  after_plan_s: float = 0.0, hand_from: str = "commands") -> np.ndarray:
    """Regression rows from one trial's swing-up segment, as the robot itself observed it.

    u is the commanded hand acceleration (the paper's), or with `hand_from` "encoders" the
    acceleration the hand really made over the frame (its joint sensors'; beyond the paper,
    see `fit_servo`).

    States come from smoothing the trial's vision measurements offline (stamped at capture
    time, so the delay drops out). Kept: open-loop frames before the balance controller took
    over, not at the workspace limit, and inside the span the measurements cover, plus up to
    `after_plan_s` of the free swing after the plan when the balance controller never took
    over (the hand parking gently: the same region of states, other hand motions). Frames
    after the switch (or after the pendulum was lost) are left out: the balance controller's
    large commands are not followed by the hand, and they corrupt the fit.
    """
    states_at = _smoothed_states(record, lam)
    if record.switch_frame >= 0:
        last = record.switch_frame
    else:
        last = record.open_loop_frames + int(round(after_plan_s / FRAME_DT))
    covered = record.t + FRAME_DT <= record.measured_t[-1] - 0.05
    frames = np.arange(min(last, record.commanded.size))
    keep = frames[covered[frames] & ~record.at_limit[frames] & ~record.at_limit[frames + 1]]
    if keep.size == 0:
        return np.empty((0, len(ROW_COLUMNS)))
    hand = record.hand_accel if hand_from == "encoders" else record.commanded
    return np.column_stack([
        np.full(keep.size, trial), keep, states_at[keep], hand[keep],
        states_at[keep + 1, 0], states_at[keep + 1, 1],
    ])


HAND_SOURCES = ("commands", "encoders")  # what a training row's u can be


def eq1_residual(rows: np.ndarray, angle_at: str = "mid_frame", window: int = 6) -> float:
    """RMS residual (rad/s) of Eq. 1's regression on `window`-frame sums: what it leaves
    unexplained in the rows (`fit_parametric`'s fit)."""
    features, targets = eq1_regression_data(rows, angle_at, window)
    if len(targets) < 2:
        return float("nan")
    coefficients = linear_coefficients(features, targets)
    return float(np.sqrt(np.mean((features @ coefficients - targets) ** 2)))


def hand_source(record: TrialRecord, lam: float | None, after_plan_s: float, angle_at: str,
                window: int, ratio: float) -> tuple[str, dict[str, float]]:
    """Beyond the paper (model.hand_from = auto): what the task model's u is, chosen on the
    first trial. The paper's commanded acceleration unless Eq. 1 fitted with it leaves more
    than `ratio` times the residual it leaves fitted with the hand's own (encoder)
    acceleration, i.e. unless the servo's lag is more than the model can absorb; then the
    encoders', the plan driving the hand through the identified servo (`fit_servo`). Returns
    the choice and both residuals (rad/s).

    Measured on trial 1: 0.89-1.36 times on the paper's robot (seeds 0-9), 3.1-8.7 on the
    drawn plants whose servo lag (0.038-0.040 s) kept Eq. 1 on the commands undershooting.
    """
    residuals = {source: eq1_residual(training_rows(record, 1, lam, after_plan_s, source),
                                      angle_at, window) for source in HAND_SOURCES}
    lagging = residuals["commands"] > ratio * residuals["encoders"]
    return ("encoders" if lagging else "commands"), residuals


def _smoothed_states(record: TrialRecord, lam: float | None) -> np.ndarray:
    """The trial's states at frame times, estimated offline from its vision measurements."""
    states, _ = smooth(record.measured_t, record.measured[:, 0], record.measured[:, 1],
                       at=record.t, lam=lam)
    return states


def model_angle(theta: np.ndarray, theta_dot: np.ndarray, angle_at: str) -> np.ndarray:
    """The angle at which Eq. 1's gravity and hand terms are evaluated for frame k.

    "frame_start" is the paper's literal theta_k. "mid_frame" is theta_k + dt theta_dot_k / 2:
    at 60 Hz the fast upswing moves theta by up to 0.17 rad in a frame, and the start-of-frame
    angle biases the regression (measured here: the gravity and hand coefficients come out
    10% apart when fitted separately, 5% apart at mid-frame), which the planner's sensitivity
    near upright turns into overshoot.
    """
    if angle_at == "mid_frame":
        return theta + 0.5 * FRAME_DT * theta_dot
    return theta


def window_sums(rows: np.ndarray, angle_at: str, window: int) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 1 summed over `window` consecutive frames: regressors and targets for (a1, a2).

    Summing theta_dot[m+1] - theta_dot[m] = -a1 theta_dot[m] + a2 f[m] over frames k..k+w-1
    gives theta_dot[k+w] - theta_dot[k] = -a1 (theta[k+w] - theta[k]) / dt + a2 sum f[m]. The
    regressors then come from angles and the exact commands, not from estimated velocities,
    whose noise biases a one-step regression on them (errors in variables: measured here, a1
    came out 0.034 and a2 2% low); the longer sum also averages the noise of the target
    (seeds 0-9 succeed by trial 3 for 9 of 10 with 6 frames, 7 of 10 with 1). Windows never
    cross a gap (a left-out frame) or a trial boundary.
    """
    gravity_term = _gravity_term(rows, angle_at)
    regressors, targets = [], []
    for start in range(len(rows) - window + 1):
        end = start + window - 1
        block = rows[start : end + 1]
        if block[-1, TRIAL] != block[0, TRIAL] or block[-1, FRAME] - block[0, FRAME] != end - start:
            continue
        targets.append(rows[end, THETA_DOT_NEXT] - rows[start, THETA_DOT_K])
        regressors.append([-(rows[end, THETA_NEXT] - rows[start, THETA_K]) / FRAME_DT,
                           gravity_term[start : end + 1].sum()])
    return np.array(regressors).reshape(-1, 2), np.array(targets)


def _gravity_term(rows: np.ndarray, angle_at: str) -> np.ndarray:
    """sin(theta) + u cos(theta) / g of Eq. 1 for each row."""
    theta = model_angle(rows[:, THETA_K], rows[:, THETA_DOT_K], angle_at)
    return np.sin(theta) + rows[:, U_K] * np.cos(theta) / GRAVITY


def linear_coefficients(features: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Linear regression without an intercept (scikit-learn's): the coefficients."""
    from sklearn.linear_model import LinearRegression

    return LinearRegression(fit_intercept=False).fit(features, targets).coef_.astype(float)


def eq1_regression_data(rows: np.ndarray, angle_at: str, window: int
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 1's regressors and targets on `window`-frame sums, one-frame ones where the rows
    hold too few whole windows."""
    features, targets = window_sums(rows, angle_at, window)
    if len(targets) < 2:
        features, targets = window_sums(rows, angle_at, 1)
    return features, targets


def fit_parametric(rows: np.ndarray, angle_at: str = "mid_frame", window: int = 6) -> TaskModel:
    """Eq. 1 by linear regression (no intercept) on `window`-frame sums (see `window_sums`)."""
    features, targets = eq1_regression_data(rows, angle_at, window)
    alpha1, alpha2 = (float(v) for v in linear_coefficients(features, targets))
    return TaskModel(kind="parametric", alpha1=alpha1, alpha2=alpha2, n_frames=int(len(rows)),
                     angle_at=angle_at)


# The nonparametric model's inputs are LWR_INPUTS, in the order of its bandwidths; theta is
# an angle.
LWR_PERIODIC = (0,)


@dataclass(frozen=True)
class LocalModelSettings:
    """The nonparametric model's hyperparameters and search (conf/model/lwr/default.yaml)."""

    ridge: float
    cutoff: float
    oversmoothing: float
    search: BandwidthSearch
    bandwidths: tuple[float, ...] | None = None  # fixed instead of cross-validated
    inputs: tuple[str, ...] = LWR_INPUTS  # the candidate inputs; the others are left out
    required: tuple[str, ...] = ("u",)  # inputs cross-validation may not leave out
    local_form: str = "control_affine"  # or "linear" (see `affine_input`)


def lwr_data(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """LWR inputs (theta, theta_dot, x, x_dot, u) and targets theta_dot[k+1] - theta_dot[k].

    The model predicts theta_dot[k+1] as theta_dot[k] plus the locally weighted estimate of
    the change, so that shrinking a local fit (ridge, oversmoothing) shrinks it towards "the
    velocity stays" rather than towards the mean velocity of the neighbours.
    """
    inputs = rows[:, THETA_K:U_K + 1]  # theta, theta_dot, x, x_dot, u: adjacent columns
    return inputs, rows[:, THETA_DOT_NEXT] - rows[:, THETA_DOT_K]


def local_model(model: TaskModel, rows: np.ndarray) -> LocallyWeightedRegression:
    """The fitted LWR estimator of a nonparametric task model on its training rows."""
    from stages.fit.lwr import LocallyWeightedRegression

    inputs, targets = lwr_data(rows)
    # JSON has no infinity: an input left out is stored as null.
    bandwidths = tuple(np.inf if model.bandwidths[name] is None else model.bandwidths[name]
                       for name in LWR_INPUTS)
    return LocallyWeightedRegression(
        bandwidths=bandwidths, periodic=LWR_PERIODIC, ridge=model.ridge, cutoff=model.cutoff,
        affine_in=affine_input(model.local_form),
    ).fit(inputs, targets)


def affine_input(local_form: str | None) -> int | None:
    """The LWR input the local models are affine in: the control u, for "control_affine".

    A generic assumption about a mechanical system driven by a force or acceleration (its
    response is affine in the drive, with a gain that depends on the state), not Eq. 1: a
    local linear model takes the hand's effect as the same wherever its neighbours are,
    and beyond the data, where the planner goes, that is wrong (measured: replaying the next
    trial's commands, the energy at the transition came out 0.86 of the full swing's 2 off
    with local linear models and 0.43 with control-affine ones, against 0.16 for Eq. 1).
    """
    if local_form in (None, "linear"):
        return None
    if local_form == "control_affine":
        return LWR_INPUTS.index("u")
    raise ValueError(f"unknown local model form {local_form!r}")


def fit_nonparametric(rows: np.ndarray, settings: LocalModelSettings) -> TaskModel:
    """§4: LWR bandwidths by cross-validation (or fixed), times the oversmoothing factor (§7)."""
    from stages.fit.lwr import tune_bandwidths

    inputs, targets = lwr_data(rows)
    if settings.bandwidths is None:
        used = np.isin(LWR_INPUTS, settings.inputs)
        tuned, rmse = tune_bandwidths(inputs, targets, LWR_PERIODIC, settings.ridge,
                                      settings.search, groups=rows[:, TRIAL], used=used,
                                      required=np.isin(LWR_INPUTS, settings.required),
                                      affine_in=affine_input(settings.local_form))
    else:
        tuned, rmse = np.asarray(settings.bandwidths, dtype=float), None
    return TaskModel(
        kind="nonparametric", alpha1=None, alpha2=None, n_frames=int(len(rows)),
        cv_bandwidths=dict(zip(LWR_INPUTS, tuned.tolist(), strict=True)),
        bandwidths=dict(zip(LWR_INPUTS, (tuned * settings.oversmoothing).tolist(), strict=True)),
        cv_rmse=rmse, ridge=settings.ridge, cutoff=settings.cutoff,
        local_form=settings.local_form,
    )


def fit_task_model(kind: str, rows: np.ndarray, angle_at: str = "mid_frame", window: int = 6,
                   local: LocalModelSettings | None = None) -> TaskModel:
    """Stage `fit`: the task model of the configured kind from all training rows so far."""
    if len(rows) == 0:
        return TaskModel(kind=kind, alpha1=None, alpha2=None, n_frames=0, angle_at=angle_at)
    if kind == "parametric":
        return fit_parametric(rows, angle_at, window)
    if kind == "nonparametric" and local is not None:
        return fit_nonparametric(rows, local)
    raise ValueError(f"unknown model kind {kind!r}")


def balance_system(coefficients: np.ndarray, dt: float = FRAME_DT,
                   servo: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Discrete (A, B) for (theta, theta_dot, x, x_dot) with Eq. 3 as the theta_dot row.

    The other rows integrate with forward Euler at the 60 Hz frame time; with the paper's Eq. 3
    coefficients and Eq. 4 weights this reproduces the paper's Eq. 5 gains. With a servo model
    (`fit_servo`: the hand's acceleration over frame k is a[k] = p1 a[k-1] + p2 a[k-2] +
    b0 u[k] + b1 u[k-1]) the state also carries a[k-1], a[k-2] and u[k-1], and Eq. 3's hand
    term acts through a[k] (the balancing data's accelerations are the hand's own).
    """
    a = np.array([[1.0, dt, 0.0, 0.0], coefficients[:4], [0.0, 0.0, 1.0, dt], [0.0, 0.0, 0.0, 1.0]])
    b = np.array([[0.0], [coefficients[4]], [0.0], [dt]])
    if servo is None:
        return a, b
    p1, p2, b0, b1 = servo
    accel_row = np.array([p1, p2, b1])  # a[k] on (a[k-1], a[k-2], u[k-1]), plus b0 u[k]
    big_a = np.zeros((7, 7))
    big_a[:4, :4] = a
    big_a[:4, 4:] = b @ accel_row[None, :]
    big_a[4, 4:] = accel_row  # the next a[k-1] is a[k]
    big_a[5, 4] = 1.0  # the next a[k-2] is a[k-1]
    big_b = np.vstack([b * b0, [[b0]], [[0.0]], [[1.0]]])  # the next u[k-1] is u[k]
    return big_a, big_b


def balance_gain(coefficients: np.ndarray, q: list[float], r: float,
                 servo: np.ndarray | None = None) -> np.ndarray:
    """Eq. 5: the LQR gain K (u = -K x) for the Eq. 3 model and Eq. 4 weights (control.dlqr).

    With a servo model the gain has three more entries, on a[k-1], a[k-2], u[k-1] (unweighted).
    """
    import control  # here, not at the top: it takes about 1 s to import, the other stages none

    a, b = balance_system(np.asarray(coefficients, dtype=float), servo=servo)
    weights = np.diag([*q, 0.0, 0.0, 0.0][: a.shape[0]])
    gain, _, _ = control.dlqr(a, b, weights, np.array([[r]]))
    return np.asarray(gain).ravel()


def catch_hand_response(policy: BalancePolicy, frames: int) -> np.ndarray:
    """The hand's position over `frames` frames of a catch by the balance policy (Eq. 3 closed
    by Eq. 5), from a unit hand offset (column 0) and a unit hand velocity (column 1) with the
    pendulum upright and at rest and the servo at rest: (frames, 2).

    The closed loop is linear, so a catch of the hand handed over at (x, x_dot) takes it to
    `response @ (x, x_dot)`, plus the part of where the pendulum arrives (which Δθ moves, and
    the planner's catch term leaves out).
    """
    servo = None if policy.servo is None else np.asarray(policy.servo, dtype=float)
    a, b = balance_system(np.asarray(policy.coefficients, dtype=float), servo=servo)
    if np.size(policy.gain) != a.shape[0]:
        raise ValueError(f"a balance gain of {np.size(policy.gain)} entries for a state of "
                         f"{a.shape[0]}: the policy's servo model is missing")
    closed = a - b @ np.asarray(policy.gain, dtype=float)[None, :]
    state = np.zeros((a.shape[0], 2))
    state[2, 0] = state[3, 1] = 1.0
    response = np.empty((frames, 2))
    for k in range(frames):
        response[k] = state[2]
        state = closed @ state
    return response


def fit_servo(records: list[TrialRecord]) -> np.ndarray | None:
    """The servo as its encoders see it: a[k] = p1 a[k-1] + p2 a[k-2] + b0 u[k] + b1 u[k-1].

    u the commanded and a the realised hand acceleration per frame, by least squares over the
    open-loop frames of the trials so far (away from the workspace limits); None without data.
    The balance controller (Eq. 5) is designed with it: Eq. 3 was fitted to a human hand that
    does what it means to, the robot's hand lags its commands (measured: at 0.03 s of actuator
    lag the catch ran the hand into its workspace limit, at 0.015 s the same states were
    caught within 0.2 m).
    """
    rows, targets = [], []
    for record in records:
        n = record.open_loop_frames
        if record.switch_frame >= 0:
            n = min(n, record.switch_frame)
        u, a = record.commanded, record.hand_accel
        for k in range(2, n):
            if not record.at_limit[k - 2: k + 2].any():
                rows.append((a[k - 1], a[k - 2], u[k], u[k - 1]))
                targets.append(a[k])
    if len(rows) < 8:
        return None
    return np.linalg.lstsq(np.array(rows), np.array(targets), rcond=None)[0]


def plannable_servo(servo: np.ndarray | None) -> list[float] | None:
    """The servo model if the planner can drive the hand through it: stable (both poles inside
    the unit circle), or None."""
    if servo is None:
        return None
    p1, p2, _, _ = servo
    if np.max(np.abs(np.roots([1.0, -p1, -p2]))) >= 1.0:
        return None
    return [float(v) for v in servo]


def fit_balance(data: BalanceData, q: list[float], r: float,
                servo: np.ndarray | None = None) -> BalancePolicy:
    """§5: fit Eq. 3 to balancing data by linear regression, then design the Eq. 5 policy for
    the robot's servo (`fit_servo`; None: a hand that does what it is told)."""
    features = np.column_stack([data.states[:-1], data.accel[:-1]])
    coefficients = linear_coefficients(features, data.states[1:, 1])
    return BalancePolicy(coefficients=coefficients, gain=balance_gain(coefficients, q, r, servo),
                         servo=servo)
