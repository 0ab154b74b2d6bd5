"""Shared vocabulary: the typed values that flow between stages.

Conventions are the paper's (Eq. 1, Eq. 6): theta = 0 is upright and the pendulum starts hanging
at theta = -pi; the state is (theta, theta_dot, x, x_dot); the control is u = x_ddot, the hand's
horizontal acceleration. Angles are unwrapped (continuous), so a swing-up from -pi ends near 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from stages.options import LwrInput, TaskParameter

THETA, THETA_DOT, X, X_DOT = 0, 1, 2, 3
STATE_NAMES = ("theta", "theta_dot", "x", "x_dot")
# The nonparametric model's candidate inputs (§4): the state and the hand acceleration u.
LWR_INPUTS = tuple(name.value for name in LwrInput)  # (*STATE_NAMES, "u")
GRAVITY = 9.81
FRAME_DT = 1.0 / 60.0  # the vision and control rate of the paper (60 Hz)
# §6.3's c paces the demonstration by 1 + c t / T; at c = -1/2 and below that pace reaches zero
# before the end of the demonstrated swing-up, so c searches stay above it.
SLOWEST_C = -0.5
# The task parameters of §6.3's direct task-level learning, LearnerState and Target fields: the
# shifts of the desired pendulum angle and angular velocity at the planned transition, and the
# pace c of the demonstration.
TASK_PARAMETERS = tuple(name.value for name in TaskParameter)


@dataclass(frozen=True)
class Demonstration:
    """An ingested demonstration (§2): smoothed states at 60 Hz and its swing-up segment.

    `states[k]` is (theta, theta_dot, x, x_dot) at `t[k]`, `accel[k]` the hand acceleration;
    frames `0 .. transition` are the swing-up, the rest is the demonstrator's balancing.
    """

    source: str
    t: np.ndarray
    states: np.ndarray
    accel: np.ndarray
    transition: int

    @property
    def swing_states(self) -> np.ndarray:
        """States of the swing-up segment, frames 0..transition inclusive."""
        return self.states[: self.transition + 1]

    @property
    def swing_accel(self) -> np.ndarray:
        """Hand accelerations applied over the swing-up segment (one per frame step)."""
        return self.accel[: self.transition]


@dataclass(frozen=True)
class BalanceData:
    """Balancing data (§5): smoothed states and hand accelerations near upright."""

    source: str
    states: np.ndarray
    accel: np.ndarray


@dataclass(frozen=True)
class BalancePolicy:
    """The balance primitive (§5): the local linear model (Eq. 3) and its LQR gain (Eq. 5).

    `coefficients` predict theta_dot[k+1] from (theta, theta_dot, x, x_dot, x_ddot);
    the policy is u = -gain @ state, and from `hold_after_frames` after the take-over
    u = -hold_gain @ state where a hold gain is given. `servo` is the servo model the gains
    were designed for (`stages.fit.fit_servo`), None for a hand that does what it is told
    (Eq. 5 as the paper's).
    """

    coefficients: np.ndarray
    gain: np.ndarray
    servo: np.ndarray | None = None
    hold_gain: np.ndarray | None = None
    hold_after_frames: int = 0


@dataclass(frozen=True)
class PendulumLosses:
    """What brakes the swinging pendulum in the estimator's model (§3, beyond the paper):
    theta_ddot gets -damping_per_s theta_dot - friction_rad_s2 sign(theta_dot)."""

    damping_per_s: float
    friction_rad_s2: float


@dataclass(frozen=True)
class TaskModel:
    """A learned swing-up task model (§4).

    Parametric: Eq. 1 with (alpha1, alpha2); `angle_at` is where in the frame its angle terms
    are evaluated ("mid_frame" or "frame_start"). Nonparametric: locally weighted regression
    on the training database, with `bandwidths` per input (the cross-validated
    `cv_bandwidths` times the oversmoothing factor), its `ridge`, kernel `cutoff` and
    `local_form` ("control_affine" or "linear" local models), and the
    cross-validated RMSE of theta_dot[k+1]. `n_frames` is how many robot frames it was fitted
    on (0 before any trial).
    """

    kind: str
    alpha1: float | None
    alpha2: float | None
    n_frames: int
    angle_at: str = "mid_frame"
    bandwidths: dict[str, float] | None = None
    cv_bandwidths: dict[str, float] | None = None
    cv_rmse: float | None = None
    ridge: float | None = None
    cutoff: float | None = None
    local_form: str | None = None  # nonparametric: "control_affine" or "linear"
    # Beyond the paper (model.hand_from = encoders): the model's u is the hand's own
    # acceleration, and the planner drives it through this servo model, (p1, p2, b0, b1) of
    # `stages.fit.fit_servo`; None: u is the command.
    servo: list[float] | None = None


@dataclass(frozen=True)
class ArrivalBand:
    """The arrivals the learner's model of its catch brings to balance along a family of
    targets (the demonstration with one task parameter of §6.3 varied, `parameter`): the values
    tried and which were caught, the longest run of caught values (`low`, `high`; None: none),
    the arrival energies at its ends (`stages.task.arrival_energy`) and the value whose arrival
    energy is midway between them (`centre`)."""

    parameter: str
    values: tuple[float, ...]
    caught: tuple[bool, ...]
    low: float | None
    high: float | None
    energy_low: float | None
    energy_high: float | None
    centre: float | None


@dataclass(frozen=True)
class Target:
    """The desired swing-up trajectory of the reward (Eq. 6) after task-level adjustments.

    `states` (N+1, 4) is what the plan tracks; `accel` (N,) the demonstrated hand accelerations
    on the target's clock, the planner's starting point (`c` changes the horizon N). The task
    parameters are the whole adjustment; `base_c` and `base_delta_theta` the part of it the
    planner chose before any search (the centre of the catchable `band`); `aim_energy` the
    arrival energy at the end of the target without the search's adjustments, which a search
    steers the realised arrival to (None: imitation).
    """

    states: np.ndarray
    accel: np.ndarray
    delta_theta: float
    c: float
    terminal_velocity: float = 0.0
    base_c: float = 0.0
    base_delta_theta: float = 0.0
    aim_energy: float | None = None
    band: ArrivalBand | None = None


@dataclass(frozen=True)
class Plan:
    """A hand trajectory for one trial: commanded accelerations per 60 Hz frame (§6.1).

    `kind` is "imitation" (the demonstrated hand motion) or "planned"; `states` is what the
    planner's model predicts (the demonstration for imitation); `cost` the Eq. 6 objective.
    """

    kind: str
    accel: np.ndarray
    states: np.ndarray
    target: Target
    knots: np.ndarray
    cost: float
    iterations: int
    reaches_capture: bool


@dataclass
class TrialRecord:
    """What happened in one executed trial, at the 60 Hz frame rate.

    `true_states` from the physics; `measured` the delayed noisy vision (theta, x) stamped at
    capture time `measured_t`; `estimated` the Kalman estimate predicted forward to `t`;
    `commanded` the acceleration sent; `hand_accel` the realised hand acceleration;
    `mode` 0 open loop, 1 balance; `at_limit` frames where the hand touched its workspace limit.
    """

    t: np.ndarray
    true_states: np.ndarray
    measured_t: np.ndarray
    measured: np.ndarray
    estimated: np.ndarray
    commanded: np.ndarray
    hand_accel: np.ndarray
    mode: np.ndarray
    at_limit: np.ndarray
    switch_frame: int  # -1 if the balance controller never took over
    open_loop_frames: int

    def arrays(self) -> dict[str, np.ndarray]:
        """All array fields by name (for saving)."""
        return {k: np.asarray(v) for k, v in self.__dict__.items()}


@dataclass(frozen=True)
class Evaluation:
    """The verdict on one trial (§6): success, outcome and the figures a user compares."""

    success: bool
    outcome: str  # success | undershoot | overshoot | caught_then_lost | workspace_hit
    max_height: float  # 0 hanging, 0.5 horizontal, 1 upright
    cost: float  # Eq. 6 on the executed swing-up against the (adjusted) target
    transition_deviation: float  # |actual - planned| theta at the planned transition [rad]
    balanced_s: float


@dataclass
class LearnerState:
    """What carries from one trial to the next: the direct task-level search (§6.3).

    `searched` is the task parameter the search moves (set when it starts: the strategy's, or
    the one `adjust=auto` chose).
    """

    delta_theta: float = 0.0
    c: float = 0.0
    terminal_velocity: float = 0.0
    searched: str | None = None
    adjusting: bool = False
    step: float = 0.0
    low: float | None = None  # largest value known to undershoot
    high: float | None = None  # smallest value known to overshoot
    # The secant's trials of the searched parameter: (value, signed arrival miss) in order.
    tried: list[list[float]] = field(default_factory=list)
    succeeded: bool = False
    last_plan: list[float] | None = None  # hand accelerations of the last planned trial
    history: list[dict] = field(default_factory=list)


def task_parameters(source: Target | LearnerState) -> dict[str, float]:
    """The task parameters of a target, or those a learner state adjusts the next one by."""
    return {name: float(getattr(source, name)) for name in TASK_PARAMETERS}
