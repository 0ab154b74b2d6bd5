"""Task conventions shared by the stages: angles, height, the capture region and Eq. 6.

theta = 0 is upright, theta = -pi hanging (§2); the balance controller takes over in the
capture region (§5); the reward is the deviation from the demonstration plus effort (Eq. 6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stages.vocabulary import GRAVITY, THETA, THETA_DOT


def wrap_angle(theta: np.ndarray | float) -> np.ndarray | float:
    """Angle from upright wrapped to [-pi, pi)."""
    return (np.asarray(theta) + np.pi) % (2 * np.pi) - np.pi


def height_fraction(theta: np.ndarray | float) -> np.ndarray | float:
    """Height of the pendulum tip as a fraction: 0 hanging, 0.5 horizontal, 1 upright."""
    return (1.0 + np.cos(theta)) / 2.0


def arrival_energy(state: np.ndarray, length: float) -> float:
    """The pendulum's energy as a height fraction, (1 + cos theta) / 2 + theta_dot^2 l / 4g:
    0 hanging at rest, 1 upright at rest (the idealised pendulum of length `length`)."""
    theta, theta_dot = float(state[THETA]), float(state[THETA_DOT])
    return 0.5 * (1.0 + np.cos(theta)) + theta_dot * theta_dot * length / (4.0 * GRAVITY)


def in_capture_region(
    states: np.ndarray, angle_rad: float, velocity_rad_s: float
) -> np.ndarray | bool:
    """§5: within `angle_rad` of upright, |theta_dot| below `velocity_rad_s`, moving upright.

    The paper's rule also admits states moving away from upright; LQR catches those only by
    running the hand into the workspace limit, so theta * theta_dot <= 0 is required too.
    """
    states = np.asarray(states)
    theta = wrap_angle(states[..., THETA])
    theta_dot = states[..., THETA_DOT]
    return (
        (np.abs(theta) < angle_rad)
        & (np.abs(theta_dot) < velocity_rad_s)
        & (theta * theta_dot <= 0.0)
    )


def capture_depth(state: np.ndarray, angle_rad: float, velocity_rad_s: float) -> float:
    """How deep inside the capture region a state is: the smallest fraction of a bound left.

    Positive exactly inside `in_capture_region` (up to its boundary) and continuous in the
    state, so an integrator's event can place a crossing of a tighter region precisely.
    """
    theta = float(wrap_angle(state[THETA]))
    theta_dot = float(state[THETA_DOT])
    return min(1.0 - abs(theta) / angle_rad, 1.0 - abs(theta_dot) / velocity_rad_s,
               -theta * theta_dot / (angle_rad * velocity_rad_s))


@dataclass(frozen=True)
class Eq6Weights:
    """Diagonal weights of the Eq. 6 reward: state deviation, effort, and the transition state.

    The last planned frame (the transition to balance) is weighted by `transition` on top of
    `state`.
    """

    state: np.ndarray
    control: float
    transition: np.ndarray

    def residuals(self, states: np.ndarray, accel: np.ndarray, target: np.ndarray) -> np.ndarray:
        """Residuals whose squared sum is the cost (states, target: frames 0..N; accel: 0..N-1)."""
        deviation = states[1:] - target[1:]
        tracked = deviation * np.sqrt(self.state)
        terminal = deviation[-1] * np.sqrt(self.transition)
        effort = accel * np.sqrt(self.control)
        return np.concatenate([tracked.ravel(), terminal, effort])

    def cost(self, states: np.ndarray, accel: np.ndarray, target: np.ndarray) -> float:
        """Eq. 6: sum_k (x_k - x^d_k)^T W (x_k - x^d_k) + R u_k^2, plus the transition term."""
        residuals = self.residuals(states, accel, target)
        return float(residuals @ residuals)


# Every swing-up starts hanging at rest, the hand centred: (theta, theta_dot, x, x_dot).
START = np.array([-np.pi, 0.0, 0.0, 0.0])
