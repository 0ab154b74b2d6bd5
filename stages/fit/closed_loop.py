"""The Eq. 3 model closed by the Eq. 5 gain (§5): its discrete system and the catch it makes.

Apart from the LQR design (`stages.fit.balance`), so that the planner, which needs the catch's
hand motion, does not load python-control.
"""

from __future__ import annotations

import numpy as np

from stages.vocabulary import FRAME_DT, BalancePolicy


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


def closed_loop(policy: BalancePolicy, gain: np.ndarray) -> np.ndarray:
    """A - B K: Eq. 3 (with the policy's servo) closed by `gain`, one of the policy's gains."""
    servo = None if policy.servo is None else np.asarray(policy.servo, dtype=float)
    a, b = balance_system(np.asarray(policy.coefficients, dtype=float), servo=servo)
    if np.size(gain) != a.shape[0]:
        raise ValueError(f"a balance gain of {np.size(gain)} entries for a state of "
                         f"{a.shape[0]}: the policy's servo model is missing")
    return a - b @ np.asarray(gain, dtype=float)[None, :]


def _hand_positions(policy: BalancePolicy, state: np.ndarray, frames: int,
                    first_frame: int = 0) -> np.ndarray:
    """The hand's position over `frames` frames of the closed loop from `state` (columns:
    initial states), the catch gain switching to the hold gain as the executor switches it;
    `first_frame` is the frame after the take-over `state` is at."""
    catch = closed_loop(policy, policy.gain)
    hold = catch if policy.hold_gain is None else closed_loop(policy, policy.hold_gain)
    response = np.empty((frames, state.shape[1]))
    for k in range(frames):
        response[k] = state[2]
        state = (hold if first_frame + k >= policy.hold_after_frames else catch) @ state
    return response


def catch_hand_response(policy: BalancePolicy, frames: int) -> np.ndarray:
    """The hand's position over `frames` frames of a catch by the balance policy: (frames, 2).

    The catch is Eq. 3 closed by Eq. 5, from a unit hand offset (column 0) and a unit hand
    velocity (column 1) with the pendulum upright and at rest and the servo at rest.

    The closed loop is linear, so a catch of the hand handed over at (x, x_dot) takes it to
    `response @ (x, x_dot)`, plus the part of where the pendulum arrives (which Δθ moves, and
    the planner's catch term leaves out).
    """
    state = np.zeros((np.size(policy.gain), 2))
    state[2, 0] = state[3, 1] = 1.0
    return _hand_positions(policy, state, frames)


def push_hand_response(policy: BalancePolicy, frames: int, blind_frames: int,
                       after_frames: int) -> np.ndarray:
    """The hand's position over `frames` frames after a push of 1 rad/s on theta_dot while the
    policy balances at rest, `after_frames` after the take-over: (frames,).

    For `blind_frames` (the camera's delay) the controller does not see the push and holds
    the hand still; then it acts on the true state. The closed loop is linear: a push of
    v rad/s moves the hand v times as far.
    """
    a, _ = balance_system(np.asarray(policy.coefficients, dtype=float),
                          servo=None if policy.servo is None else np.asarray(policy.servo))
    state = np.zeros(a.shape[0])
    state[1] = 1.0
    for _ in range(blind_frames):
        state = a @ state
    seen = _hand_positions(policy, state[:, None], frames - blind_frames,
                           after_frames + blind_frames)[:, 0]
    return np.concatenate([np.zeros(blind_frames), seen])
