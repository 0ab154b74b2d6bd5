"""The desired swing-up: the demonstration after direct task-level adjustments (§6.3)."""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from stages.vocabulary import FRAME_DT, SLOWEST_C, Demonstration, Target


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
    velocity there grows by 1 + c, and the plan's best compromise can end with less energy than
    at c = 0. Here the demonstrated path is kept and the clock along it changes: the target at
    time t is the demonstration at tau(t) = t + c t^2 / (2 T), so every velocity, the pendulum's
    and the hand's, is the demonstrated one times tau'(t) = 1 + c t / T, and the swing-up ends
    in the demonstrated transition state, earlier (c > 0, with more energy) or later (c < 0,
    less). The pace is exact and the swing-up ends on the frame nearest to tau = T, up to half a
    frame short of the transition or past it (into the demonstrator's recorded catch), so the
    target moves with c continuously between changes of horizon. (A pace rounded to end exactly
    on a frame would make c a step function, and a binary search on it could jump from a target
    that undershoots straight to one that overshoots.) Angles and positions between the samples
    follow cubic Hermite splines through the demonstrated velocities; the hand's acceleration is
    the demonstrated one times tau'^2 plus its velocity times tau''.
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
