"""Where a moving hand would stop: the point the plan keeps inside the workspace."""

from __future__ import annotations

import numpy as np


def stopping_point(states: np.ndarray, braking_accel: float) -> tuple[np.ndarray, np.ndarray]:
    """Where the hand would stop braking at `braking_accel` from each state, and d/d x_dot.

    x + x_dot |x_dot| / (2 a). The plan keeps this point, not only the hand, inside the
    workspace: at the transition the balance controller takes over a moving hand, and a hand
    planned to arrive near the limit at speed runs into it, and no controller within the
    acceleration limit can stop it.
    """
    x, x_dot = states[:, 2], states[:, 3]
    return x + x_dot * np.abs(x_dot) / (2 * braking_accel), np.abs(x_dot) / braking_accel
