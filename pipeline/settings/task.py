"""The task's conventions from the config: the capture region and the Eq. 6 weights."""

from __future__ import annotations

import numpy as np

from pipeline.config import Config, StateWeights
from stages.task import Eq6Weights


def capture(config: Config) -> tuple[float, float]:
    """§5's capture region: (angle, velocity) bounds."""
    return config.capture.angle_rad, config.capture.velocity_rad_s


def in_state_order(weights: StateWeights) -> np.ndarray:
    """State weights in state order (theta, theta_dot, x, x_dot)."""
    return np.array([weights.theta, weights.theta_dot, weights.x, weights.x_dot])


def reward(config: Config) -> Eq6Weights:
    """The Eq. 6 weights of the planner config (the plan's objective and the reported cost)."""
    p = config.planner
    return Eq6Weights(state=in_state_order(p.weights), control=p.control_weight,
                      transition=in_state_order(p.transition_weights))
