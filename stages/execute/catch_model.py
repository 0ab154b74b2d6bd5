"""The catch as the learner knows it (§5): which arrivals its balance controller brings to rest.

From what the learner has, never the simulator's plant: the balance policy it fitted (Eq. 3 closed
by the Eq. 5 gains, designed for the servo it identified), the estimator's idealised pendulum
with its fitted losses, the capture region, and the hand's workspace and acceleration limit.
From an arrival state at the plan's end the executor's own laws run on that model
(`stages.execute.balance_law`): the hand parked until the pendulum enters the capture region,
then the balance policy, its commands kept inside the braking envelope and passed through the
servo model. The estimate the executor acts on is taken as exact: with the pendulum model the
estimator predicts with, its prediction over the vision delay is. The arrival is caught if the
pendulum then stays within the success angle for the hold time with the hand off the
workspace limit.

The catchable band is the run of caught arrivals along a one-parameter family of them (the
demonstrated swing-up at the paces of §6.3's c, say); the planner aims at its centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from stages.execute.balance_law import balance_command, balance_gain_at, park_command
from stages.execute.envelope import braking_envelope
from stages.execute.pendulum_model import CommandHistory, ideal_propagate
from stages.task import arrival_energy, in_capture_region
from stages.vocabulary import FRAME_DT, ArrivalBand, BalancePolicy, PendulumLosses

# The hand counts as at its workspace limit this close to it, as the executor's record says.
LIMIT_TOLERANCE_M = 1e-3


@dataclass(frozen=True)
class CatchModel:
    """What the learner knows of its catch (see the module)."""

    policy: BalancePolicy
    length: float  # the estimator's pendulum [m]
    losses: PendulumLosses
    workspace: float  # the hand's limit [m]
    accel_limit: float  # [m/s^2]
    capture_angle: float
    capture_velocity: float
    success_angle: float
    hold_s: float
    wait_s: float  # how long after the plan's end the pendulum may take to enter the region


@dataclass(frozen=True)
class Arrival:
    """A state at the plan's end and the hand's last two accelerations and command before it
    (the servo model's state)."""

    state: np.ndarray
    accel: tuple[float, float]
    command: float


def hand_acceleration(policy: BalancePolicy, u: float, past: tuple[float, float, float]) -> float:
    """The hand's acceleration over a frame commanded u, as the identified servo gives it
    (`stages.fit.fit_servo`; without one, the command itself)."""
    if policy.servo is None:
        return u
    p1, p2, b0, b1 = (float(v) for v in policy.servo)
    return p1 * past[0] + p2 * past[1] + b0 * u + b1 * past[2]


def caught(model: CatchModel, arrival: Arrival) -> bool:
    """Whether the learner's model of its catch brings this arrival to balance (see the module)."""
    wait = round(model.wait_s / FRAME_DT)
    hold = round(model.hold_s / FRAME_DT)
    frames = wait + hold
    hand = CommandHistory(frames)
    state = np.asarray(arrival.state, dtype=float)
    a1, a2, u1 = arrival.accel[0], arrival.accel[1], arrival.command
    switch, held = -1, 0
    limit = model.workspace - LIMIT_TOLERANCE_M
    for k in range(frames):
        if switch < 0 and in_capture_region(state, model.capture_angle, model.capture_velocity):
            switch = k
        if switch < 0:
            if k >= wait:
                return False
            u = park_command(float(state[2]), float(state[3]))
        else:
            u = balance_command(balance_gain_at(model.policy, k - switch), state, (a1, a2, u1))
        lowest, highest = braking_envelope(float(state[2]), float(state[3]), model.workspace,
                                           model.accel_limit)
        u = min(max(u, lowest), highest)
        a = hand_acceleration(model.policy, u, (a1, a2, u1))
        a2, a1, u1 = a1, a, u
        hand.set(k, a)
        state = ideal_propagate(state, k * FRAME_DT, (k + 1) * FRAME_DT, model.length, hand,
                                model.losses.damping_per_s, model.losses.friction_rad_s2)
        if switch < 0:
            continue
        angle = abs((float(state[0]) + math.pi) % (2 * math.pi) - math.pi)
        if abs(float(state[2])) >= limit or angle > 0.5 * math.pi:
            return False
        held = held + 1 if angle < model.success_angle else 0
        if held >= hold:
            return True
    return False


def catch_band(model: CatchModel, parameter: str, family: list[tuple[float, Arrival]]
               ) -> ArrivalBand:
    """The band of a one-parameter family of arrivals (value, arrival), in the order of value:
    its longest run of caught arrivals, their energies at its ends, and the value (linear
    between the family's) whose energy is midway."""
    values = tuple(float(v) for v, _ in family)
    flags = tuple(caught(model, arrival) for _, arrival in family)
    best: tuple[int, int] | None = None
    start = None
    for i, flag in enumerate((*flags, False)):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            if best is None or i - start > best[1] - best[0]:
                best = (start, i)
            start = None
    if best is None:
        return ArrivalBand(parameter, values, flags, None, None, None, None, None)
    run = range(best[0], best[1])
    energies = np.array([arrival_energy(family[i][1].state, model.length) for i in run])
    middle = 0.5 * (energies[0] + energies[-1])
    order = np.argsort(energies)
    centre = float(np.interp(middle, energies[order], np.array(values)[list(run)][order]))
    return ArrivalBand(parameter, values, flags, values[best[0]], values[best[1] - 1],
                       float(energies[0]), float(energies[-1]), centre)
