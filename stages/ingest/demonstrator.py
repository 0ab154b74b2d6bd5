"""A synthetic human demonstrator, because we have no recorded human (§2, §5).

The human swings up a *different* pendulum (an ideal point mass of its own length, no friction)
with a number of pumps, then balances it, and separately balances the robot's pendulum for
30 s with small perturbations. Both are recorded the way the vision system sees them: pendulum
angle and hand position only, at 60 Hz, with noise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stages.errors import InputError
from stages.task import capture_depth
from stages.vocabulary import FRAME_DT, GRAVITY

# The human's balance reward: the paper's Eq. 4 weights (its gains resemble the human's, §5).
HUMAN_BALANCE_Q = np.diag([1200.0, 25.0, 125.0, 50.0])
HUMAN_BALANCE_R = np.array([[1.5]])

# The designed swing-up ends this fraction of each bound inside the capture region: far more
# than the last bits in which CPUs differ, so whether it ends inside never rests on them, and
# little enough to leave the demonstration's motion as it was.
CAPTURE_MARGIN = 0.001


@dataclass(frozen=True)
class Recording:
    """Positions as the vision system records them: time [s], angle [rad], hand [m]."""

    t: np.ndarray
    theta: np.ndarray
    x: np.ndarray


def point_mass_dynamics(state: np.ndarray, accel: float, length: float) -> np.ndarray:
    """Continuous dynamics of an ideal pendulum on a moving hand (the continuous Eq. 1)."""
    theta, theta_dot, _, x_dot = state
    theta_ddot = (GRAVITY * np.sin(theta) + accel * np.cos(theta)) / length
    return np.array([theta_dot, theta_ddot, x_dot, accel])


def human_balance_gain(length: float) -> np.ndarray:
    """The human's balancing feedback: continuous LQR on the linearised upright pendulum."""
    import control  # here (1.2 s): only the synthetic balancing data need it, once cached

    a = np.array(
        [[0, 1, 0, 0], [GRAVITY / length, 0, 0, 0], [0, 0, 0, 1], [0, 0, 0, 0]], dtype=float
    )
    b = np.array([[0.0], [1.0 / length], [0.0], [1.0]])
    gain, _, _ = control.lqr(a, b, HUMAN_BALANCE_Q, HUMAN_BALANCE_R)
    return np.asarray(gain).ravel()


def solve_ivp(*args, **kwargs):
    """scipy's `solve_ivp`, imported on first use: most jobs take the demonstrator's motions
    from a cache (`pipeline.motion_cache`) and never integrate, and scipy.integrate takes
    0.35 s to import."""
    from scipy.integrate import solve_ivp as integrate

    return integrate(*args, **kwargs)


def _simulate(fun, state0, t_end: float, max_step: float = 1e-3):
    """Integrate a closed-loop or open-loop ODE with dense output."""
    return solve_ivp(fun, (0.0, t_end), state0, dense_output=True, rtol=1e-9, atol=1e-9,
                     max_step=max_step)


def energy_swing_up(length: float, accel_max: float, kick_sign: float,
                    capture: tuple[float, float], horizon: float = 6.0):
    """A human-like swing-up: pump energy towards the upright's, keep the hand near centre.

    The hand acceleration u = a_max tanh(-k E theta_dot cos(theta) / a_max) raises the energy
    E = l^2 theta_dot^2 / 2 + g l (cos(theta) - 1) towards 0 (upright at rest), since
    dE/dt = l theta_dot u cos(theta); a short kick starts the swing; a weak PD keeps the hand
    near the centre. Integration stops `CAPTURE_MARGIN` inside the capture region of §5
    (`capture`: its angle [rad] and angular velocity [rad/s]).
    """
    kick_s, energy_gain, centre_kp, centre_kv = 0.2, 40.0, 10.0, 6.0

    def accel(t: float, s: np.ndarray) -> float:
        """The human's hand acceleration at time t in state s: kick, then pump and centre."""
        theta, theta_dot, x, x_dot = s
        if t < kick_s:
            return kick_sign * accel_max * np.sin(np.pi * t / kick_s)
        energy = 0.5 * length**2 * theta_dot**2 + GRAVITY * length * (np.cos(theta) - 1.0)
        pump = accel_max * np.tanh(-energy_gain * energy * theta_dot * np.cos(theta) / accel_max)
        return pump - centre_kp * x - centre_kv * x_dot

    def captured(t: float, s: np.ndarray) -> float:
        """The integration's stop event: zero `CAPTURE_MARGIN` inside the capture region."""
        return capture_depth(s, *capture) - CAPTURE_MARGIN

    captured.terminal = True
    captured.direction = 1.0
    return solve_ivp(
        lambda t, s: point_mass_dynamics(s, accel(t, s), length),
        (0.0, horizon), np.array([-np.pi, 0.0, 0.0, 0.0]), events=captured,
        dense_output=True, rtol=1e-8, atol=1e-8, max_step=2e-3,
    )


def design_swing_up(pumps: int, length: float, hand_range: float,
                    capture: tuple[float, float], pump_accel: float | None = None):
    """The human's swing-up with `pumps` half swings before the final rise to theta = 0.

    It ends inside the `capture` region (angle [rad], angular velocity [rad/s]).

    With `pump_accel` None the human pumps as hard as the asked number of pumps allows: the
    largest pumping acceleration (from a fixed grid, so the result is deterministic) that gives
    `pumps` pumps, ends rising towards 0 from below, and keeps the hand within `hand_range`.
    A given `pump_accel` [m/s^2] is used as it is, and must give such a swing-up.
    """
    # At theta = -pi a positive hand acceleration swings the pendulum to theta < -pi: one pump
    # (one back-swing) starts that way, two pumps start the other way.
    kick_sign = 1.0 if pumps % 2 else -1.0
    candidates = np.arange(16.0, 2.0, -0.25) if pump_accel is None else [pump_accel]
    for accel_max in candidates:
        sol = energy_swing_up(length, float(accel_max), kick_sign, capture)
        end = sol.y[:, -1]
        if (sol.status == 1 and abs(end[0]) < 1.0 and count_half_swings(sol.y[0]) == pumps
                and np.abs(sol.y[2]).max() <= hand_range):
            return sol
    pumping = "" if pump_accel is None else f" pumping at {pump_accel} m/s^2"
    raise InputError(
        f"demo.demonstrator: no {pumps}-pump swing-up of a {length} m pendulum{pumping} keeps "
        f"the hand within {hand_range} m: change length_m, hand_range_m or pump_accel_m_s2"
    )


def count_half_swings(theta: np.ndarray) -> int:
    """Turning points of the pendulum before it reaches the top (pumps of the swing-up)."""
    velocity = np.diff(theta)
    moving = velocity[np.abs(velocity) > 1e-4]
    return int(np.sum(np.diff(np.sign(moving)) != 0))


def record(motion: Recording, angle_noise: float, position_noise: float,
           rng: np.random.Generator) -> Recording:
    """Sample a motion as the vision system does: positions only, with measurement noise."""
    return Recording(
        t=motion.t,
        theta=motion.theta + rng.normal(0.0, angle_noise, motion.t.size),
        x=motion.x + rng.normal(0.0, position_noise, motion.t.size),
    )


def swing_up_motion(pumps: int, length: float, hand_range: float,
                    capture: tuple[float, float], balance_after: float,
                    pump_accel: float | None = None) -> Recording:
    """The human's swing-up with `pumps` pumps, then `balance_after` s of balancing, at 60 Hz
    and without noise: a function of its arguments only (`design_swing_up`'s, and the rest)."""
    swing = design_swing_up(pumps, length, hand_range, capture, pump_accel)
    duration = swing.t[-1]
    gain = human_balance_gain(length)
    balance = _simulate(
        lambda t, s: point_mass_dynamics(s, float(-gain @ s), length), swing.y[:, -1],
        max(balance_after, FRAME_DT),
    )
    n_frames = int(np.floor((duration + balance_after) / FRAME_DT)) + 1
    t = np.arange(n_frames) * FRAME_DT
    states = np.where(t <= duration, swing.sol(np.minimum(t, duration)),
                      balance.sol(np.clip(t - duration, 0.0, balance.t[-1])))
    return Recording(t=t, theta=states[0], x=states[2])


def demonstrate_swing_up(
    pumps: int,
    length: float,
    hand_range: float,
    capture: tuple[float, float],
    balance_after: float,
    angle_noise: float,
    position_noise: float,
    rng: np.random.Generator,
    pump_accel: float | None = None,
) -> Recording:
    """A recorded human swing-up with `pumps` pumps, then `balance_after` s of balancing."""
    motion = swing_up_motion(pumps, length, hand_range, capture, balance_after, pump_accel)
    return record(motion, angle_noise, position_noise, rng)


@dataclass(frozen=True)
class Wavering:
    """The random part of a balancing demonstration: the hand's tones and the pushes."""

    freq: np.ndarray  # Hz
    phase: np.ndarray  # rad
    pushes: np.ndarray  # rad/s, one every `PUSH_EVERY_S`


PUSH_EVERY_S = 2.0
N_TONES = 12


def draw_wavering(duration: float, push_std: float, rng: np.random.Generator) -> Wavering:
    """The hand's tones (0.2-3 Hz) and the pushes (std `push_std`) of `duration` s."""
    freq = rng.uniform(0.2, 3.0, N_TONES)
    phase = rng.uniform(0.0, 2 * np.pi, N_TONES)
    pushes = rng.normal(0.0, push_std, int(np.ceil(duration / PUSH_EVERY_S)))
    return Wavering(freq, phase, pushes)


def balancing_motion(length: float, duration: float, hand_noise_std: float,
                     wavering: Wavering) -> Recording:
    """The balanced pendulum's motion at 60 Hz without noise: a function of its arguments."""
    gain = human_balance_gain(length)
    amplitude = hand_noise_std * np.sqrt(2.0 / N_TONES)
    freq, phase = wavering.freq, wavering.phase

    def wavering_dynamics(time: float, s: np.ndarray) -> np.ndarray:
        """The balanced pendulum's dynamics with the hand's smooth random wavering on top."""
        wobble = amplitude * np.sum(np.sin(2 * np.pi * freq * time + phase))
        return point_mass_dynamics(s, float(-gain @ s) + wobble, length)

    t = np.arange(int(round(duration / FRAME_DT))) * FRAME_DT
    state, pieces = np.zeros(4), []
    for i, push in enumerate(wavering.pushes):
        state = state + np.array([0.0, push, 0.0, 0.0])
        sol = solve_ivp(wavering_dynamics, (i * PUSH_EVERY_S, (i + 1) * PUSH_EVERY_S), state,
                        dense_output=True, rtol=1e-8, atol=1e-10, max_step=FRAME_DT)
        pieces.append(sol)
        state = sol.y[:, -1]
    index = np.minimum((t / PUSH_EVERY_S).astype(int), len(pieces) - 1)
    states = np.stack([pieces[i].sol(time) for i, time in zip(index, t, strict=True)], axis=1)
    return Recording(t=t, theta=states[0], x=states[2])


def demonstrate_balancing(
    length: float,
    duration: float,
    push_std: float,
    hand_noise_std: float,
    angle_noise: float,
    position_noise: float,
    rng: np.random.Generator,
) -> Recording:
    """§5: the human balancing a pendulum for `duration` s with an unsteady hand.

    On top of the balancing feedback the human's hand wavers: a smooth random acceleration,
    a sum of sinusoids of 0.2-3 Hz with total std `hand_noise_std`. The wavering is what lets a
    regression tell the hand's effect apart from the state's (pure feedback data are
    collinear); being smooth, and measured (it is part of the hand's motion), it leaves no
    unmodelled disturbance for a 60 Hz regression to confuse with the state. Occasional small
    pushes (std `push_std` of angular velocity, every 2 s) keep the pendulum moving.
    """
    wavering = draw_wavering(duration, push_std, rng)
    motion = balancing_motion(length, duration, hand_noise_std, wavering)
    return record(motion, angle_noise, position_noise, rng)
