"""The executor's feedback laws after the open-loop motion (§5): the catch's and the parking's.

Shared by the executor (`stages.execute.trial`) and the learner's model of its own catch
(`stages.execute.catch_model`), so that what the learner predicts is what the robot does.
"""

from __future__ import annotations

import math

import numpy as np

from stages.vocabulary import BalancePolicy

# After the open-loop motion, if the balance controller has not taken over, the hand is
# brought to rest at the centre by a critically damped reference (rad/s).
PARK_BANDWIDTH = 4.0


def balance_gain_at(policy: BalancePolicy, frames_since_switch: int) -> np.ndarray:
    """The Eq. 5 gain the policy applies this many frames after its take-over: the catch's,
    then from `hold_after_frames` on its hold gain where it has one."""
    if policy.hold_gain is not None and frames_since_switch >= policy.hold_after_frames:
        return policy.hold_gain
    return policy.gain


def balance_command(gain: np.ndarray, state: np.ndarray, past: tuple[float, float, float]
                    ) -> float:
    """Eq. 5's u = -K x on the state (its angle wrapped); a gain designed for the servo also
    feeds back its recent accelerations and command, `past` = (a[k-1], a[k-2], u[k-1])."""
    # wrap_angle in plain floats (the same arithmetic as numpy's remainder).
    wrapped = state.copy()
    wrapped[0] = (float(wrapped[0]) + math.pi) % (2 * math.pi) - math.pi
    u = float(-gain[:4] @ wrapped)
    if gain.size == 7:
        u -= float(gain[4:] @ np.array(past))
    return u


def park_command(position: float, velocity: float) -> float:
    """The critically damped command that brings the hand to rest at the centre."""
    return -PARK_BANDWIDTH**2 * position - 2 * PARK_BANDWIDTH * velocity
