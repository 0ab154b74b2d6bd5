"""Which way a failed trial's energy must move: undershoot or overshoot (§6.3)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from stages.evaluate.evaluation import went_over_the_top
from stages.task import arrival_energy, wrap_angle
from stages.vocabulary import GRAVITY, Evaluation, Plan, TrialRecord


def excess_energy_at_switch(record: TrialRecord, pendulum_length: float) -> float:
    """The pendulum's energy at the balance controller's takeover above what brings it upright.

    Per unit inertia, theta_dot^2 / 2 - g/l (1 - cos theta) for the idealised pendulum of
    length `pendulum_length` (§3, the estimator's). > 0: it would pass upright.
    """
    theta, theta_dot = record.true_states[record.switch_frame, :2]
    upright = (1.0 - np.cos(wrap_angle(float(theta)))) * GRAVITY / pendulum_length
    return 0.5 * float(theta_dot) ** 2 - upright


def energy_direction(record: TrialRecord, evaluation: Evaluation, capture_angle: float,
                     pendulum_length: float | None = None) -> float:
    """+1 if the trial had too little energy (undershoot), -1 if too much (overshoot).

    Only the motion before the hand first touched its workspace limit counts: after that the
    pendulum falls uncontrolled, and whether the fall goes over the top depends on differences
    far below anything the learner sets (plans that differ in rounding alone can fall either
    way). When the balance controller took over and lost the pendulum without it going over
    the top, and `pendulum_length` is given, the energy at the takeover says which way
    (`excess_energy_at_switch`): a catch of a pendulum arriving too fast runs the hand into the
    limit as surely as one arriving too slow, and counting it as short of energy would send the
    search the wrong way.
    """
    if evaluation.outcome == "overshoot":
        return -1.0
    hits = np.flatnonzero(record.at_limit)
    first_hit = int(hits[0]) if hits.size else record.t.size
    controlled = replace(record, true_states=record.true_states[:first_hit])
    if went_over_the_top(controlled, capture_angle):
        return -1.0
    took_over = 0 <= record.switch_frame < first_hit
    if pendulum_length is not None and took_over and not evaluation.success:
        return -1.0 if excess_energy_at_switch(record, pendulum_length) > 0 else 1.0
    return 1.0


def plan_end_energies(plan: Plan, record: TrialRecord, pendulum_length: float
                      ) -> tuple[float, float]:
    """The arrival energy at the plan's last frame: as the plan predicted it on the learned
    model, and as the learner then estimated it on the robot."""
    end = plan.states.shape[0] - 1
    return (arrival_energy(plan.states[end], pendulum_length),
            arrival_energy(record.estimated[end], pendulum_length))


def arrival_miss(plan: Plan, record: TrialRecord, pendulum_length: float | None) -> float | None:
    """How far the pendulum's energy at the plan's end, as the learner estimated it, missed the
    target's aim (`Target.aim_energy`): + too much. None for the imitation or without an aim."""
    aim = plan.target.aim_energy
    if plan.kind != "planned" or aim is None or pendulum_length is None:
        return None
    return plan_end_energies(plan, record, pendulum_length)[1] - aim
