"""Whether the robot's hand can follow a demonstrated swing-up: its demand against the limits.

A swing-up is made by the work the hand does on the pendulum: with Eq. 1's pendulum the energy
grows at l theta_dot cos(theta) x_ddot, so a hand limited to |x_ddot| <= a does the work of the
demonstration clipped at a. What a demonstration asks of the hand is the smallest limit that
keeps a given share of its pumping work (its peak acceleration is a brief spike a limited hand
merely rounds off), and the hand's travel from its start, against the workspace.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stages.vocabulary import Demonstration


@dataclass(frozen=True)
class HandDemand:
    """What a demonstrated swing-up asks of the hand."""

    accel: float  # m/s^2: the limit that keeps the asked share of its pumping work
    peak_accel: float  # m/s^2: its largest hand acceleration
    travel: float  # m: its largest distance from the hand's start


@dataclass(frozen=True)
class HandLimits:
    """What the robot's hand can give, and where that comes from (for a message)."""

    accel: float  # m/s^2
    workspace: float  # m, either way from the centre
    origin: str  # e.g. "half of 10 N over 1.1 kg"


def pumping_work(demo: Demonstration, limit: float) -> float:
    """The work (per l, per unit mass) the demonstrated swing-up's hand does on the pendulum,
    its accelerations clipped at `limit`: the sum of theta_dot cos(theta) x_ddot over frames."""
    theta, theta_dot = demo.swing_states[:-1, 0], demo.swing_states[:-1, 1]
    accel = np.clip(demo.swing_accel, -limit, limit)
    return float(np.sum(theta_dot * np.cos(theta) * accel))


def hand_demand(demo: Demonstration, work_share: float) -> HandDemand:
    """The demand of the demonstration's swing-up segment; `work_share` of its pumping work is
    what the hand's acceleration limit must keep."""
    peak = float(np.max(np.abs(demo.swing_accel)))
    full = pumping_work(demo, peak)
    # The smallest of the swing's own |x_ddot| values at which the clipped work is the share.
    levels = np.unique(np.abs(demo.swing_accel))
    enough = [a for a in levels if pumping_work(demo, float(a)) >= work_share * full]
    travel = float(np.max(np.abs(demo.swing_states[:, 2] - demo.states[0, 2])))
    return HandDemand(accel=float(enough[0]) if enough else peak, peak_accel=peak,
                      travel=travel)


def fits(demand: HandDemand, limits: HandLimits) -> bool:
    """Whether the hand's acceleration limit and workspace give what the swing-up asks."""
    return demand.accel <= limits.accel and demand.travel <= limits.workspace


def shortfall(demand: HandDemand, limits: HandLimits, remedies: list[str]) -> str | None:
    """One line saying what the swing-up asks for and what the robot gives, with the remedies
    to try; None where it fits."""
    if fits(demand, limits):
        return None
    return (f"warning: the demonstration asks the hand for {describe(demand)}; the robot gives "
            f"{limits.accel:.1f} m/s² ({limits.origin}) and ±{limits.workspace:g} m: try "
            f"{' or '.join(remedies) if remedies else 'a stronger actuator'}")


def describe(demand: HandDemand) -> str:
    """The demand in words, e.g. 7.7 m/s² (peak 19.2) and 1.48 m of travel."""
    return (f"{demand.accel:.1f} m/s² (peak {demand.peak_accel:.1f}) and {demand.travel:.2f} m "
            "of travel")
