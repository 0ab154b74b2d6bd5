"""Stage `plan` (§6.1, §6.3): the swing-up on a parametric model, its Jacobian, the targets."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from test_balance import PAPER_EQ3, PAPER_EQ4_Q, PAPER_EQ4_R

from pipeline.settings.plan import planner as planner_settings
from stages.fit.balance import balance_gain
from stages.fit.closed_loop import catch_hand_response
from stages.plan.hand import hand_motion
from stages.plan.knots import knot_basis
from stages.plan.predictors import theta_dot_model
from stages.plan.rollout import rollout
from stages.plan.solver import optimise_knots
from stages.plan.swing_up import plan_swing_up
from stages.plan.target import adjusted_target, final_swing_start
from stages.task import in_capture_region
from stages.vocabulary import FRAME_DT, BalancePolicy, TaskModel

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics

START = np.array([-np.pi, 0.0, 0.0, 0.0])
# Close to the paper's trial-2 fit (alpha1 = 0.0056, alpha2 = 0.5506).
MODEL = TaskModel(kind="parametric", alpha1=0.006, alpha2=0.55, n_frames=57)


@pytest.fixture(scope="module")
def plan(config, demo):
    return plan_swing_up(MODEL, adjusted_target(demo, 0.0, 0.0), START, planner_settings(config))


def test_plan_ends_in_the_capture_region_on_its_model(config, demo, plan):
    assert plan.kind == "planned"
    assert plan.reaches_capture is True
    assert in_capture_region(plan.states[-1], config.capture.angle_rad,
                             config.capture.velocity_rad_s)
    assert plan.accel.shape == (demo.transition,)
    assert plan.states.shape == (demo.transition + 1, 4)
    np.testing.assert_array_equal(plan.states[0], START)
    # The states are the model's own rollout of the planned accelerations.
    states = rollout(theta_dot_model(MODEL), START, plan.accel).states
    np.testing.assert_allclose(plan.states, states, atol=1e-12)
    assert np.all(np.abs(plan.accel) <= config.robot.hand.accel_limit_m_s2 + 1e-9)


def test_a_plan_through_a_servo_drives_the_hand_it_models(config, demo, plan):
    """model.hand_from = encoders: the plan's states are the model's rollout of the servo's
    response to the planned commands; a servo that does what it is told plans as none does,
    a lagging one is commanded ahead of the hand's planned motion."""
    target, settings = adjusted_target(demo, 0.0, 0.0), planner_settings(config)
    exact = plan_swing_up(TaskModel(**{**MODEL.__dict__, "servo": [0.0, 0.0, 1.0, 0.0]}),
                          target, START, settings)
    np.testing.assert_allclose(exact.accel, plan.accel, atol=1e-9)
    servo = [0.9, -0.2, 0.2, 0.1]  # unit gain: (0.2 + 0.1) / (1 - 0.9 + 0.2)
    lagging = plan_swing_up(TaskModel(**{**MODEL.__dict__, "servo": servo}), target, START,
                            settings)
    hand = hand_motion(servo, lagging.accel)
    np.testing.assert_allclose(lagging.states, rollout(theta_dot_model(MODEL), START,
                                                       hand).states, atol=1e-12)
    assert lagging.reaches_capture is True
    # The hand's motion is about the plan without a servo; the commands lead it.
    assert np.sqrt(np.mean((hand - plan.accel) ** 2)) < 0.3 * np.sqrt(np.mean(plan.accel ** 2))
    lead = np.argmax(np.correlate(lagging.accel, hand, "full")) - (hand.size - 1)
    assert lead < 0


def test_planned_hand_stays_inside_workspace_minus_margin(config, plan):
    # The margin is held by a stiff penalty: to within 0.1 mm, not exactly.
    limit = config.robot.hand.workspace_m - config.planner.workspace_margin_m
    assert np.abs(plan.states[:, 2]).max() <= limit + 1e-4


def test_planned_hand_stays_inside_the_workspace(config, plan):
    assert np.abs(plan.states[:, 2]).max() < config.robot.hand.workspace_m


def test_the_plan_hands_over_a_hand_the_catch_keeps_inside_the_workspace(config, demo, plan):
    """planner.catch_horizon_s: with a balance controller whose catch takes the handed-over
    hand 1.5 times as far as the paper's Eq. 5 does, the plan without the catch term hands
    over a hand that catch would run out of the workspace; with it, the catch stays inside
    (the stiff penalty: to 0.1 mm) and the plan still ends in the capture region."""
    policy = BalancePolicy(PAPER_EQ3, balance_gain(PAPER_EQ3, PAPER_EQ4_Q, PAPER_EQ4_R))
    far = 1.5 * catch_hand_response(policy, round(3.0 / FRAME_DT))
    limit = config.robot.hand.workspace_m - config.planner.workspace_margin_m
    assert np.abs(far @ plan.states[-1, 2:]).max() > limit + 0.05
    settings = replace(planner_settings(config), catch_response=tuple(map(tuple, far.tolist())))
    careful = plan_swing_up(MODEL, adjusted_target(demo, 0.0, 0.0), START, settings)
    assert np.abs(far @ careful.states[-1, 2:]).max() <= limit + 1e-4
    assert careful.reaches_capture is True
    assert abs(careful.states[-1, 3]) < abs(plan.states[-1, 3])
    # A catch the plan without the term already keeps inside changes nothing.
    near = 0.5 * far
    assert np.abs(near @ plan.states[-1, 2:]).max() < limit
    settings = replace(settings, catch_response=tuple(map(tuple, near.tolist())))
    same = plan_swing_up(MODEL, adjusted_target(demo, 0.0, 0.0), START, settings)
    np.testing.assert_array_equal(same.accel, plan.accel)


def test_the_planner_settings_carry_the_trials_own_catch(config, tmp_path):
    """planner_settings with the balance policy of a trial's model JSON: the catch of that
    policy over planner.catch_horizon_s; none with 0 or without a policy."""
    from pipeline import io
    from pipeline.config import compose

    policy = BalancePolicy(PAPER_EQ3, balance_gain(PAPER_EQ3, PAPER_EQ4_Q, PAPER_EQ4_R))
    io.write_json(tmp_path / "model.json", {"balance": policy})
    loaded = io.load_balance(tmp_path / "model.json")
    assert loaded.servo is None
    np.testing.assert_allclose(planner_settings(config, loaded).catch_response,
                               catch_hand_response(policy, round(3.0 / FRAME_DT)))
    assert planner_settings(config).catch_response == ()
    off = compose(["tracking=off", "planner.catch_horizon_s=0"])
    assert planner_settings(off, loaded).catch_response == ()


@pytest.mark.parametrize("angle_at", ["mid_frame", "frame_start"])
def test_rollout_sensitivities_match_central_differences(demo, angle_at):
    model = TaskModel(kind="parametric", alpha1=0.006, alpha2=0.55, n_frames=57,
                      angle_at=angle_at)
    predict = theta_dot_model(model)
    _, basis = knot_basis(demo.transition, 6)
    knots = np.linalg.lstsq(basis, demo.swing_accel, rcond=None)[0]
    sens = rollout(predict, START, basis @ knots, basis).sensitivities
    assert sens.shape == (demo.transition + 1, 4, knots.size)
    step = 1e-4
    numeric = np.empty_like(sens)
    for j in range(knots.size):
        dq = np.zeros_like(knots)
        dq[j] = step
        plus = rollout(predict, START, basis @ (knots + dq)).states
        minus = rollout(predict, START, basis @ (knots - dq)).states
        numeric[:, :, j] = (plus - minus) / (2 * step)
    # Per state variable and knot, relative to that sensitivity's largest value.
    scale = np.max(np.abs(numeric), axis=0, keepdims=True)
    assert np.all(scale > 0)
    relative = np.max(np.abs(sens - numeric) / scale)
    assert relative < 1e-5


def _final_swing_start(theta: np.ndarray) -> int:
    """For one pump: the final swing starts at the back-swing's lowest angle (below -pi)."""
    return int(np.argmin(theta))


@pytest.mark.parametrize(("parameter", "column"), [("delta_theta", 0),
                                                 ("terminal_velocity", 1)])
@pytest.mark.parametrize("shift", [0.5, 0.7, -0.5])
def test_a_transition_shift_moves_its_variable_only_over_the_final_swing(demo, parameter,
                                                                         column, shift):
    """§6.3: delta_theta shifts the desired angle at the transition, terminal_velocity the
    desired angular velocity, each ramped in over the final swing, positive along the swing."""
    base = demo.swing_states
    target = adjusted_target(demo, **{parameter: shift})
    assert getattr(target, parameter) == shift and target.c == 0.0
    other = "terminal_velocity" if parameter == "delta_theta" else "delta_theta"
    assert getattr(target, other) == 0.0
    direction = np.sign(base[-1, 1])
    assert direction > 0  # the one-pump final swing rises from -pi towards 0
    assert target.states[-1, column] - base[-1, column] == pytest.approx(direction * shift,
                                                                         abs=1e-12)
    start = _final_swing_start(base[:, 0])
    assert abs(final_swing_start(base[:, 0]) - start) <= 1
    assert base[start, 0] < -np.pi
    np.testing.assert_array_equal(target.states[:start], base[:start])
    # Only that variable changes, and monotonically from 0 to the shift over the final swing.
    untouched = [j for j in range(4) if j != column]
    np.testing.assert_array_equal(target.states[:, untouched], base[:, untouched])
    np.testing.assert_array_equal(target.accel, demo.swing_accel)
    ramp = (target.states[:, column] - base[:, column]) * direction / shift
    assert np.all(np.diff(ramp) >= -1e-12) and ramp.min() >= -1e-12


def test_zero_adjustment_is_the_demonstration(demo):
    target = adjusted_target(demo, 0.0, 0.0)
    np.testing.assert_array_equal(target.states, demo.swing_states)


@pytest.mark.parametrize("c", [0.3, -0.2])
def test_c_paces_the_demonstration_by_1_plus_c_t_over_t(demo, c):
    """§6.3: velocities scale by 1 + c t / T along the demonstrated path, to its transition."""
    base = demo.swing_states
    target = adjusted_target(demo, 0.0, c)
    assert target.c == c
    n = demo.transition
    # tau(t) = t + c t^2 / (2T) reaches T after T (sqrt(1 + 2c) - 1) / c: the nearest frame ends.
    frames = round(n * (np.sqrt(1 + 2 * c) - 1) / c)
    assert target.states.shape == (frames + 1, 4) and target.accel.shape == (frames,)
    np.testing.assert_allclose(target.states[0], base[0], atol=1e-12)
    # Everywhere the pendulum is where the demonstration was at tau(t) and moves tau'(t) times
    # as fast, with the exact pace b = c / (2T).
    big_t = n * FRAME_DT
    b = c / (2 * big_t)
    t = np.arange(frames + 1) * FRAME_DT
    tau, pace = t + b * t * t, 1 + 2 * b * t
    assert abs(tau[-1] - big_t) <= 0.5 * FRAME_DT * pace[-1]  # ends within half a frame of T
    # (past the transition, the demonstration's own continuation: the demonstrator braking it)
    recorded, frame = demo.states, np.arange(demo.states.shape[0])
    np.testing.assert_allclose(target.states[:, 0],
                               np.interp(tau / FRAME_DT, frame, recorded[:, 0]), atol=0.02)
    np.testing.assert_allclose(target.states[:, 1],
                               np.interp(tau / FRAME_DT, frame, recorded[:, 1]) * pace, atol=0.1)
    # The hand's accelerations (the planner's seed) move the hand along the paced positions as
    # closely as the demonstrated accelerations move it along the demonstrated ones, allowing
    # for the per-frame sampling error, which grows with the pace squared.
    def end_of_hand(states, accel):
        x, x_dot = states[0, 2], states[0, 3]
        for u in accel:
            x, x_dot = x + FRAME_DT * x_dot + 0.5 * FRAME_DT**2 * u, x_dot + FRAME_DT * u
        return abs(x - states[-1, 2])

    assert (end_of_hand(target.states, target.accel)
            < 2 * max(pace) ** 2 * end_of_hand(base, demo.swing_accel))


def test_c_moves_the_target_continuously_within_a_horizon(demo):
    """c is searched by bisection: nearby values give nearby, different targets (not a step)."""
    def exact_frames(c):
        return demo.transition * (np.sqrt(1 + 2 * c) - 1) / c

    # a c whose swing-up ends mid-way between two whole frames, away from a change of horizon
    c = next(c for c in np.arange(0.2, 0.4, 0.01) if abs(exact_frames(c) % 1 - 0.5) < 0.25)
    frames = round(exact_frames(c))
    near = [adjusted_target(demo, 0.0, c + d).states for d in (0.0, 1e-3, 2e-3)]
    assert all(s.shape == (frames + 1, 4) for s in near)
    first, second = np.abs(near[1] - near[0]).max(), np.abs(near[2] - near[0]).max()
    assert 0.0 < first < 0.05 and second == pytest.approx(2 * first, rel=0.2)


def test_c_at_or_below_the_slowest_pace_is_refused(demo):
    with pytest.raises(ValueError, match="expected more than -0.5"):
        adjusted_target(demo, 0.0, -0.5)


@pytest.mark.parametrize("unbounded_first", [False, True])
@pytest.mark.parametrize("wanted, expected", [
    ([5.0, -12.0, 20.0], [5.0, -12.0, 20.0]),  # the minimum is inside the box
    ([5.0, -45.0, 60.0], [5.0, -30.0, 30.0]),  # it is not: the box holds
])
def test_the_knot_solver_finds_the_boxed_minimum_either_way(unbounded_first, wanted, expected):
    """A nonlinear least squares (r = sinh(q - wanted) / 10): the same answer with or without
    the unbounded first pass, inside the box or on it."""
    wanted = np.array(wanted)

    def system(q):
        return np.sinh((q - wanted) / 10.0), np.diag(np.cosh((q - wanted) / 10.0) / 10.0)

    knots, cost, evaluations = optimise_knots(system, np.zeros(3), 30.0, 200, unbounded_first)
    np.testing.assert_allclose(knots, expected, atol=1e-3)
    assert np.all(np.abs(knots) <= 30.0) and evaluations > 0
    residuals = system(knots)[0]
    assert cost == pytest.approx(residuals @ residuals, rel=1e-9, abs=1e-12)
