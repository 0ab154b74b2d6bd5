"""Stage `evaluate` (§6.2, §6.3): the binary searches of direct task-level learning."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from stages.evaluate.adjust import AdjustSettings, ParameterChoice, SearchSettings
from stages.evaluate.energy import energy_direction
from stages.evaluate.evaluation import balanced_seconds
from stages.evaluate.search import next_learner_state
from stages.vocabulary import Evaluation, LearnerState, Plan, Target, TaskModel, TrialRecord

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics

CAPTURE_ANGLE = 0.5
DELTA_THETA = AdjustSettings("delta_theta", initial=0.5, step=0.2, min_step=0.0, slope=1.0,
                             update="bisection", tolerance=0.01, min_height_gain=0.02,
                             min_parameter_change=0.01, min_plan_change=0.0, candidates={})
C_SCALING = AdjustSettings("c", initial=0.3, step=0.15, min_step=0.0, slope=1.0,
                           update="bisection", tolerance=0.01, min_height_gain=0.02,
                           min_parameter_change=0.01, min_plan_change=0.02, candidates={})
NONE = AdjustSettings("none", initial=0.0, step=0.0, min_step=0.0, slope=1.0,
                      update="bisection", tolerance=0.01, min_height_gain=0.02,
                      min_parameter_change=0.01, min_plan_change=0.0, candidates={})
# The paper's Table 1 (two-pump demonstration, parametric model): trial -> (alpha1, alpha2).
TABLE_1 = {2: (0.0063, 0.5546), 3: (0.0082, 0.5631), 4: (0.0085, 0.5651), 5: (0.0083, 0.5680)}


def record(peak_theta: float, n: int = 40) -> TrialRecord:
    """A trial whose pendulum rises from hanging (-pi) to `peak_theta` and falls back."""
    t = np.arange(n + 1) / 60.0
    theta = -np.pi + (peak_theta + np.pi) * np.sin(np.pi * np.arange(n + 1) / n)
    states = np.column_stack([theta, np.gradient(theta, t), np.zeros(n + 1), np.zeros(n + 1)])
    return TrialRecord(
        t=t, true_states=states, measured_t=t - 0.12, measured=states[:, [0, 2]],
        estimated=states.copy(), commanded=np.zeros(n), hand_accel=np.zeros(n),
        mode=np.zeros(n, dtype=np.int8), at_limit=np.zeros(n + 1, dtype=bool),
        switch_frame=-1, open_loop_frames=n,
    )


def evaluation(outcome: str, max_height: float) -> Evaluation:
    return Evaluation(success=outcome == "success", outcome=outcome, max_height=max_height,
                      cost=1.0, transition_deviation=0.3,
                      balanced_s=5.0 if outcome == "success" else 0.0)


def a_plan(kind: str = "planned", accel: np.ndarray | None = None) -> Plan:
    """A plan of the given kind (the search only looks at its kind and accelerations)."""
    accel = np.ones(40) if accel is None else accel
    target = Target(states=np.zeros((41, 4)), accel=accel, delta_theta=0.0, c=0.0)
    return Plan(kind=kind, accel=accel, states=np.zeros((41, 4)), target=target,
                knots=np.empty(0), cost=0.0, iterations=0, reaches_capture=True)


UNDERSHOOT = record(-1.2)  # the pendulum got to about 70% of the height
OVERSHOOT = record(1.0)  # past upright by more than the capture angle


def step(state: LearnerState, trial: int, outcome: str, height: float,
         adjust: AdjustSettings = DELTA_THETA, trace: TrialRecord | None = None,
         alphas: tuple[float, float] | None = None, accel: np.ndarray | None = None):
    """Evaluate planned trial `trial` with the given outcome; return the next learner state.

    The model is Table 1's for that trial unless `alphas` is given.
    """
    a1, a2 = alphas or TABLE_1.get(trial, TABLE_1[5])
    model = TaskModel(kind="parametric", alpha1=a1, alpha2=a2, n_frames=50 * trial)
    trace = trace or (OVERSHOOT if outcome == "overshoot" else UNDERSHOOT)
    return next_learner_state(state, trial, a_plan(accel=accel), model, trace,
                              evaluation(outcome, height), adjust, CAPTURE_ANGLE)


def after_imitation() -> LearnerState:
    """The learner after trial 1 (imitation: never adjusts)."""
    model = TaskModel(kind="parametric", alpha1=None, alpha2=None, n_frames=0)
    state = next_learner_state(LearnerState(), 1, a_plan("imitation"), model, UNDERSHOOT,
                               evaluation("undershoot", 0.3), DELTA_THETA, CAPTURE_ANGLE)
    assert state.delta_theta == 0.0 and not state.adjusting
    return state


def test_table_1_binary_search_from_an_undershoot_stall():
    state = step(after_imitation(), 2, "undershoot", 0.80)
    assert state.delta_theta == 0.0 and not state.adjusting  # one planned trial: no stall yet
    state = step(state, 3, "undershoot", 0.81)  # the height stopped rising: stalled
    assert state.adjusting and state.history[-1]["stalled"] is True
    assert state.delta_theta == pytest.approx(0.5)  # Table 1, trial 4
    state = step(state, 4, "undershoot", 0.82)
    assert state.delta_theta == pytest.approx(0.7)  # Table 1, trial 5: +0.2
    state = step(state, 5, "overshoot", 0.95)
    assert state.delta_theta == pytest.approx(0.6)  # bisect between 0.5 and 0.7
    assert (state.low, state.high) == (pytest.approx(0.5), pytest.approx(0.7))
    state = step(state, 6, "undershoot", 0.9)
    assert state.delta_theta == pytest.approx(0.65)
    # The history says which Δθ each trial ran with.
    assert [h["delta_theta"] for h in state.history] == pytest.approx([0, 0, 0, 0.5, 0.7, 0.6])
    assert [h["trial"] for h in state.history] == [1, 2, 3, 4, 5, 6]
    assert not state.succeeded


def test_overshoot_stall_goes_to_minus_initial():
    state = step(after_imitation(), 2, "overshoot", 0.95)
    state = step(state, 3, "overshoot", 0.95)
    assert state.adjusting
    assert state.delta_theta == pytest.approx(-0.5)
    state = step(state, 4, "overshoot", 0.95)
    assert state.delta_theta == pytest.approx(-0.7)
    state = step(state, 5, "undershoot", 0.8)
    assert state.delta_theta == pytest.approx(-0.6)


def test_going_over_the_top_counts_as_overshoot_whatever_the_outcome():
    state = step(after_imitation(), 2, "caught_then_lost", 0.99, trace=OVERSHOOT)
    state = step(state, 3, "caught_then_lost", 0.99, trace=OVERSHOOT)
    assert state.delta_theta == pytest.approx(-0.5)


def test_frozen_model_parameters_are_a_stall_even_if_the_height_rises():
    state = step(after_imitation(), 2, "undershoot", 0.6, alphas=(0.0084, 0.5690))
    state = step(state, 3, "undershoot", 0.8, alphas=(0.0084, 0.5700))  # alpha2 +0.2% only
    assert state.adjusting and state.delta_theta == pytest.approx(0.5)


def test_progress_is_no_stall():
    state = step(after_imitation(), 2, "undershoot", 0.6)
    state = step(state, 3, "undershoot", 0.8)  # higher, and alpha1 changed by 30%
    assert not state.adjusting and state.delta_theta == 0.0


def test_strategy_none_never_adjusts():
    state = after_imitation()
    for trial in (2, 3, 4, 5):
        state = step(state, trial, "undershoot", 0.8, adjust=NONE)
        assert state.delta_theta == 0.0 and state.c == 0.0 and not state.adjusting
    assert len(state.history) == 5


def test_success_is_remembered_and_stops_adjusting():
    state = step(after_imitation(), 2, "undershoot", 0.80)
    state = step(state, 3, "undershoot", 0.81)
    state = step(state, 4, "success", 1.0)
    assert state.succeeded
    assert state.delta_theta == pytest.approx(0.5)  # the value that worked is kept
    assert state.history[-1]["success"] is True


@pytest.mark.parametrize("hit_frame, direction", [(10, 1.0), (30, -1.0)])
def test_only_the_motion_before_a_workspace_hit_says_which_way_energy_was_off(hit_frame,
                                                                            direction):
    """The pendulum passes upright by the capture angle from frame 14: before a hit at 30 that
    is an overshoot; after a hit at 10 it is the uncontrolled fall, and the trial counts as
    short of energy."""
    trace = record(1.0)
    assert np.flatnonzero(trace.true_states[:, 0] > CAPTURE_ANGLE)[0] < 30
    trace.at_limit[hit_frame:] = True
    assert not np.any(trace.true_states[:10, 0] > CAPTURE_ANGLE)
    assert energy_direction(trace, evaluation("workspace_hit", 1.0), CAPTURE_ANGLE) == direction


@pytest.mark.parametrize("theta_dot, direction", [(3.0, -1.0), (1.8, 1.0)])
def test_a_lost_catch_is_judged_by_the_energy_the_pendulum_arrived_with(theta_dot, direction):
    """The balance controller takes over at 0.4 rad short of upright and the hand hits its
    limit without the pendulum going over the top: arriving at 3 rad/s (more than the
    2.31 rad/s that brings a 0.29 m pendulum to rest upright) was too much energy, at
    1.8 rad/s too little. Without the pendulum's length the trial counts as short of energy."""
    trace = record(-0.4)
    trace.switch_frame = 30
    trace.true_states[30, :2] = (-0.4, theta_dot)
    trace.at_limit[40:] = True
    lost = evaluation("workspace_hit", 0.96)
    assert np.sqrt(2 * 9.81 / 0.29 * (1 - np.cos(0.4))) == pytest.approx(2.31, abs=0.01)
    assert energy_direction(trace, lost, CAPTURE_ANGLE, pendulum_length=0.29) == direction
    assert energy_direction(trace, lost, CAPTURE_ANGLE) == 1.0
    # a takeover after the hand first hit its limit is of an uncontrolled fall: not judged
    trace.at_limit[20:] = True
    assert energy_direction(trace, lost, CAPTURE_ANGLE, pendulum_length=0.29) == 1.0


def test_balanced_seconds_counts_the_hold_after_the_switch():
    n = 120
    trace = record(-1.0, n)
    trace.true_states[:, 0] = 0.0
    trace.true_states[90:, 0] = 1.0  # falls after 1 s of the 1.5 s after the switch
    trace.switch_frame = 30
    assert balanced_seconds(trace, 0.35) == pytest.approx(60 / 60.0)
    trace.switch_frame = -1
    assert balanced_seconds(trace, 0.35) == 0.0


@pytest.mark.parametrize("first, sign", [("undershoot", 1.0), ("overshoot", -1.0)])
def test_c_binary_search_in_both_directions(first, sign):
    """§6.3: c starts at +-0.3 on a stall, steps by 0.15 until the outcome flips, then bisects."""
    other = "overshoot" if first == "undershoot" else "undershoot"
    heights = {"undershoot": 0.8, "overshoot": 1.0}
    state = step(after_imitation(), 2, first, heights[first], adjust=C_SCALING)
    state = step(state, 3, first, heights[first], adjust=C_SCALING)
    assert state.adjusting and state.c == pytest.approx(sign * 0.3)
    assert state.delta_theta == 0.0  # the other task parameter is left alone
    state = step(state, 4, first, heights[first], adjust=C_SCALING)
    assert state.c == pytest.approx(sign * 0.45)
    state = step(state, 5, other, heights[other], adjust=C_SCALING)
    assert state.c == pytest.approx(sign * 0.375)
    assert [h["c"] for h in state.history] == pytest.approx([0, 0, 0, sign * 0.3, sign * 0.45])


def test_the_c_search_never_reaches_the_slowest_pace():
    """c <= -1/2 has no pace 1 + c t / T: overshoots step toward it, halving, never onto it."""
    state = step(after_imitation(), 2, "overshoot", 1.0, adjust=C_SCALING)
    values = []
    for trial in range(3, 8):
        state = step(state, trial, "overshoot", 1.0, adjust=C_SCALING)
        values.append(state.c)
    assert values == pytest.approx([-0.3, -0.45, -0.475, -0.4875, -0.49375])


def test_an_unchanged_plan_is_a_stall_for_a_model_without_parameters():
    """The paper's nonparametric stall: new data, but the planned trajectory does not change."""
    model_free = TaskModel(kind="nonparametric", alpha1=None, alpha2=None, n_frames=100)
    accel = np.sin(np.linspace(0, 6, 40))
    state = after_imitation()
    for trial, height, change in ((2, 0.6, 0.0), (3, 0.8, 0.01)):
        state = next_learner_state(state, trial, a_plan(accel=accel * (1 + change)), model_free,
                                   UNDERSHOOT, evaluation("undershoot", height), C_SCALING,
                                   CAPTURE_ANGLE)
    assert state.history[-1]["plan_change"] == pytest.approx(0.01)
    assert state.history[-1]["stall_reasons"] == ["plan_frozen"]
    assert state.adjusting and state.c == pytest.approx(0.3)


def test_the_baseline_records_stalls_without_adjusting():
    state = step(after_imitation(), 2, "undershoot", 0.80, adjust=NONE)
    state = step(state, 3, "undershoot", 0.80, adjust=NONE)
    assert state.history[-1]["stalled"] and "no_rise" in state.history[-1]["stall_reasons"]
    assert not state.adjusting and state.delta_theta == 0.0 and state.c == 0.0


TERMINAL_VELOCITY = AdjustSettings("terminal_velocity", initial=1.0, step=0.5, min_step=0.0,
                                   slope=1.0, update="bisection", tolerance=0.01,
                                   min_height_gain=0.02, min_parameter_change=0.01,
                                   min_plan_change=0.0, candidates={})
AUTO = AdjustSettings("auto", initial=0.0, step=0.0, min_step=0.0, slope=1.0,
                      update="bisection", tolerance=0.01, min_height_gain=0.02,
                      min_parameter_change=0.01, min_plan_change=0.0,
                      candidates={"delta_theta": SearchSettings(0.5, 0.2, 0.1, 1.0),
                                  "terminal_velocity": SearchSettings(1.0, 0.5, 0.25, 1.0),
                                  "c": SearchSettings(0.3, 0.15, 0.05, 1.0)})


def test_terminal_velocity_is_searched_like_delta_theta():
    """The third §6.3 parameter: from +-initial on a stall, by step, then bisecting."""
    state = step(after_imitation(), 2, "undershoot", 0.8, adjust=TERMINAL_VELOCITY)
    state = step(state, 3, "undershoot", 0.8, adjust=TERMINAL_VELOCITY)
    assert state.searched == "terminal_velocity"
    assert state.terminal_velocity == pytest.approx(1.0)
    state = step(state, 4, "undershoot", 0.85, adjust=TERMINAL_VELOCITY)
    assert state.terminal_velocity == pytest.approx(1.5)
    state = step(state, 5, "overshoot", 1.0, adjust=TERMINAL_VELOCITY)
    assert state.terminal_velocity == pytest.approx(1.25)
    assert state.delta_theta == 0.0 and state.c == 0.0
    assert [h["terminal_velocity"] for h in state.history] == pytest.approx([0, 0, 0, 1, 1.5])
    assert [h["searched"] for h in state.history] == [None] * 3 + ["terminal_velocity"] * 2


@pytest.mark.parametrize("chosen", ["delta_theta", "terminal_velocity", "c"])
def test_auto_searches_the_chosen_parameter_from_its_own_start(chosen):
    """adjust=auto asks its chooser once, when the search starts, and records why."""
    asked = []

    def chooser(direction: float) -> ParameterChoice:
        asked.append(direction)
        return ParameterChoice(chosen, {name: float(name == chosen) for name in AUTO.candidates},
                               {chosen: {"probe": direction}})

    def auto_step(state, trial, outcome, height):
        a1, a2 = TABLE_1.get(trial, TABLE_1[5])
        model = TaskModel(kind="parametric", alpha1=a1, alpha2=a2, n_frames=50 * trial)
        trace = OVERSHOOT if outcome == "overshoot" else UNDERSHOOT
        return next_learner_state(state, trial, a_plan(), model, trace,
                                  evaluation(outcome, height), AUTO, CAPTURE_ANGLE, chooser)

    state = auto_step(after_imitation(), 2, "overshoot", 1.0)
    assert not asked  # no stall yet: nothing to choose
    state = auto_step(state, 3, "overshoot", 1.0)
    assert asked == [-1.0]  # too much energy: the search will move towards less
    search = AUTO.candidates[chosen]
    assert state.searched == chosen and getattr(state, chosen) == pytest.approx(-search.initial)
    choice = state.history[-1]["choice"]
    assert choice["parameter"] == chosen and choice["scores"][chosen] == 1.0
    state = auto_step(state, 4, "overshoot", 1.0)
    state = auto_step(state, 5, "undershoot", 0.9)
    assert len(asked) == 1  # the search stays on its parameter
    assert getattr(state, chosen) == pytest.approx(-search.initial - 0.5 * search.step)
    others = set(AUTO.candidates) - {chosen}
    assert all(getattr(state, name) == 0.0 for name in others)
    assert [h["searched"] for h in state.history] == [None, None, None, chosen, chosen]


def test_auto_without_a_chooser_is_an_error():
    state = step(after_imitation(), 2, "undershoot", 0.8, adjust=AUTO)
    with pytest.raises(ValueError, match="chooser"):
        step(state, 3, "undershoot", 0.8, adjust=AUTO)


SECANT = dataclasses.replace(C_SCALING, update="secant", min_step=0.05, slope=1.0)
LENGTH = 0.29


def aimed_plan(aim: float, base_c: float = 0.0) -> Plan:
    """A planned trial whose target aims at arrival energy `aim` (its last frame, 40)."""
    plan = a_plan()
    return dataclasses.replace(plan, target=dataclasses.replace(plan.target, aim_energy=aim,
                                                                base_c=base_c))


def arriving(energy: float, outcome: str) -> TrialRecord:
    """A trial whose estimated state at the plan's end (frame 40) has this arrival energy,
    going over the top (overshoot) or falling back."""
    trace = OVERSHOOT if outcome == "overshoot" else UNDERSHOOT
    estimated = trace.estimated.copy()
    theta = -0.5
    estimated[40] = (theta, np.sqrt((energy - 0.5 * (1 + np.cos(theta))) * 4 * 9.81 / LENGTH),
                     0.0, 0.0)
    return dataclasses.replace(trace, estimated=estimated)


def secant_step(state: LearnerState, trial: int, outcome: str, energy: float,
                plan: Plan) -> LearnerState:
    """Evaluate planned trial `trial` under the secant search."""
    model = TaskModel(kind="nonparametric", alpha1=None, alpha2=None, n_frames=50 * trial)
    return next_learner_state(state, trial, plan, model, arriving(energy, outcome),
                              evaluation(outcome, 1.0 if outcome == "overshoot" else 0.9),
                              SECANT, CAPTURE_ANGLE, pendulum_length=LENGTH)


def test_the_secant_moves_by_the_arrival_miss_once_learning_stalls():
    """Over by 0.12 twice (a stall): c moves by 0.12 at the assumed slope of 1; then a trial
    short by 0.04 brings it back by the secant between the two, inside their gap."""
    plan = aimed_plan(1.0)
    state = secant_step(after_imitation(), 2, "overshoot", 1.12, plan)
    assert not state.adjusting and state.history[-1]["arrival_miss"] == pytest.approx(0.12)
    state = secant_step(state, 3, "overshoot", 1.12, plan)
    assert state.adjusting and state.c == pytest.approx(-0.12)
    state = secant_step(state, 4, "undershoot", 0.96, plan)
    # the secant through (0, +0.12) and (-0.12, -0.04): the root at -0.09
    assert state.c == pytest.approx(-0.09)
    assert [p[0] for p in state.tried] == pytest.approx([0.0, -0.12])


def test_the_secant_keeps_the_whole_pace_above_its_floor():
    """The planner's own pace (base_c -0.3) counts towards c's floor of -1/2: the searched c
    approaches -0.2 halfway, never reaches it."""
    plan = aimed_plan(1.0, base_c=-0.3)
    state = secant_step(after_imitation(), 2, "overshoot", 1.5, plan)
    state = secant_step(state, 3, "overshoot", 1.5, plan)
    assert state.c == pytest.approx(-0.1)  # halfway to -0.2 (max_step 0.3 would pass it)
    state = secant_step(state, 4, "overshoot", 1.5, plan)
    assert state.c == pytest.approx(-0.15)
