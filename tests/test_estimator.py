"""The Kalman filter of the executor (§3) against filterpy's extended Kalman filter."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import ExtendedKalmanFilter
from scipy.linalg import block_diag

from stages.execute.estimator import DelayedVisionEstimator
from stages.execute.pendulum_model import FILTER_SUBSTEPS, CommandHistory, ideal_propagate
from stages.vocabulary import FRAME_DT

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics

LENGTH, DELAY = 0.29, 0.12
H = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])


def jacobian(state: np.ndarray, t0: float, commands: CommandHistory,
             losses: dict[str, float]) -> np.ndarray:
    """d state(t0 + dt) / d state(t0) of the filter's model over one frame, by central
    differences."""
    columns = []
    for i in range(4):
        step = np.zeros(4)
        step[i] = 1e-6
        ahead, behind = (ideal_propagate(state + sign * step, t0, t0 + FRAME_DT, LENGTH,
                                         commands, substeps=FILTER_SUBSTEPS, **losses)
                         for sign in (1.0, -1.0))
        columns.append((ahead - behind) / 2e-6)
    return np.column_stack(columns)


@pytest.mark.parametrize(("losses", "split"), [({}, 1.0),
                                               ({"damping": 0.27, "friction": 0.36}, 0.8)],
                         ids=["idealised", "losses, split frames"])
def test_the_4_state_filter_is_filterpys_extended_kalman_filter_on_the_same_model(losses,
                                                                                 split):
    """Same states, covariances and forward predictions as filterpy's generic EKF.

    The hand-written filter runs the two 2-state blocks in plain floats; filterpy runs the
    4-state filter with the model's Jacobian (here by central differences) and its update:
    for the paper's idealised pendulum on one hand acceleration a frame, and for one with the
    robot's losses on two a frame, before and after the camera's exposure (as the encoders').
    """
    rng = np.random.default_rng(3)
    n = 120
    commands = CommandHistory(n, split)
    # Swinging gently from the start: at rest the velocity sits on the friction's kink, where a
    # finite difference is no derivative.
    start = np.array([-np.pi, 0.05, 0.0, 0.0])
    ours = DelayedVisionEstimator(start, LENGTH, DELAY, 0.01, 0.003, 4.0, 4.0, commands,
                                  **losses)
    ekf = ExtendedKalmanFilter(dim_x=4, dim_z=2)
    ekf.x, ekf.P = start.reshape(4, 1).copy(), ours.P.copy()
    ekf.Q = block_diag(*([[a, b], [b, c]] for a, b, c in (ours.pendulum_noise, ours.hand_noise)))
    ekf.R = np.diag([ours.angle_var, ours.position_var])
    truth = start.copy()
    for k in range(n):
        accel = 20.0 * np.sin(0.2 * k) + rng.normal(0.0, 2.0)
        commands.set(k, accel, accel + rng.normal(0.0, 2.0) if split < 1.0 else None)
        measured_at = k * FRAME_DT - DELAY
        t0 = measured_at - FRAME_DT
        truth = ideal_propagate(truth, t0, measured_at, LENGTH, commands, **losses)
        z = truth[[0, 2]] + rng.normal(0.0, [0.01, 0.003])
        ours.update(measured_at, z)
        if k > 0:  # both filters start at -DELAY; the first measurement is there
            f = jacobian(ekf.x.ravel(), t0, commands, losses)
            ekf.x = ideal_propagate(ekf.x.ravel(), t0, measured_at, LENGTH, commands,
                                    substeps=FILTER_SUBSTEPS, **losses)[:, None]
            ekf.P = f @ ekf.P @ f.T + ekf.Q
        ekf.update(z.reshape(2, 1), HJacobian=lambda _: H, Hx=lambda x: H @ x)
        np.testing.assert_allclose(ours.x, ekf.x.ravel(), rtol=0, atol=1e-8)
        np.testing.assert_allclose(ours.P, ekf.P, rtol=1e-6, atol=1e-12)
    now = n * FRAME_DT
    np.testing.assert_allclose(ours.estimate(now), ideal_propagate(ours.x, ours.filter_time, now,
                                                                   LENGTH, commands, **losses))
