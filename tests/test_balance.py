"""§5 balance primitive: Eq. 3 model + Eq. 4 weights -> Eq. 5 LQR gain, and the fit of Eq. 3."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.config import compose
from pipeline.settings.fit import balance_design
from pipeline.settings.robot import robot_pendulum_length
from stages.fit.balance import balance_gain, fit_balance
from stages.fit.balance_design import BalanceDesign
from stages.fit.closed_loop import balance_system, catch_hand_response, push_hand_response
from stages.ingest.balancing import ingest_balancing
from stages.ingest.demonstrator import demonstrate_balancing
from stages.vocabulary import FRAME_DT, GRAVITY, BalancePolicy

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics

PAPER_EQ3 = np.array([0.47, 0.997, 0.0051, 0.0058, 0.052])
PAPER_EQ4_Q = [1200.0, 25.0, 125.0, 50.0]
PAPER_EQ4_R = 1.5
# Eq. 5 reads x_ddot = 55 theta + 10 theta_dot - 6.9 x - 9.3 x_dot; with Eq. 3's signs (a
# positive hand acceleration speeds theta up) the stabilising gain of u = -K x is:
PAPER_EQ5_K = np.array([55.0, 10.0, -6.9, -9.3])
ROBOT_LENGTH = 0.29  # §4: the pendulum length l of Eq. 1


def closed_loop_radius(coefficients: np.ndarray, gain: np.ndarray) -> float:
    """Spectral radius of A - B K for the Eq. 3 model."""
    a, b = balance_system(np.asarray(coefficients, dtype=float))
    return float(np.max(np.abs(np.linalg.eigvals(a - b @ gain[None, :]))))


@pytest.fixture(scope="module")
def paper_config():
    """The default experiment with the paper's balance controller (`balance=paper`)."""
    return compose(["seed=0", "tracking=off", "balance=paper"])


def test_paper_eq3_and_eq4_give_the_paper_eq5_gains(paper_config):
    """balance=paper holds the paper's Eq. 4 weights, all of Eq. 3 and no hold weights; on
    the paper's Eq. 3 they give its Eq. 5 gains."""
    b = paper_config.balance
    assert (b.q, b.r, b.hand_state_terms, b.hold) == (PAPER_EQ4_Q, PAPER_EQ4_R, True, None)
    gain = balance_gain(PAPER_EQ3, b.q, b.r)
    assert gain.shape == (4,)
    np.testing.assert_allclose(gain, PAPER_EQ5_K, rtol=0.02)


def test_paper_eq5_gain_stabilises_the_paper_eq3_model():
    gain = balance_gain(PAPER_EQ3, PAPER_EQ4_Q, PAPER_EQ4_R)
    assert closed_loop_radius(PAPER_EQ3, gain) < 1.0
    # Open loop the Eq. 3 pendulum is unstable: the gain is doing the work.
    assert closed_loop_radius(PAPER_EQ3, np.zeros(4)) > 1.0


def test_balance_system_has_eq3_as_theta_dot_row():
    a, b = balance_system(PAPER_EQ3)
    np.testing.assert_array_equal(a[1], PAPER_EQ3[:4])
    assert b[1, 0] == PAPER_EQ3[4]
    # theta and x integrate their velocities over one 60 Hz frame; x_dot integrates u.
    assert a[0, 1] == pytest.approx(FRAME_DT) and a[2, 3] == pytest.approx(FRAME_DT)
    assert b[3, 0] == pytest.approx(FRAME_DT)


def _balancing_data(config, tmp_path, csv_writer, noise: bool = True):
    """30 s of the synthetic human balancing the robot's pendulum, through the CSV reader."""
    from pipeline.seeds import DEMO_SEED, rng_for

    human = config.demo.demonstrator
    rec = demonstrate_balancing(
        robot_pendulum_length(config), human.balance_data_s, human.balance_push_rad_s,
        human.balance_hand_noise_m_s2, human.angle_noise_rad if noise else 0.0,
        human.position_noise_m if noise else 0.0, rng_for(config, DEMO_SEED, 1),
    )
    path = csv_writer(tmp_path / "balancing.csv", rec.t, rec.theta, rec.x)
    return ingest_balancing(path, lam=1e-3)


@pytest.fixture(scope="module")
def balancing(config, tmp_path_factory, csv_writer):
    """The pipeline's synthetic balancing data (seed 0, conf/demo/one_pump)."""
    data = _balancing_data(config, tmp_path_factory.mktemp("balance"), csv_writer)
    assert data.states.shape == (int(round(30.0 / FRAME_DT)), 4)
    return data


@pytest.fixture(scope="module")
def fitted(balancing, config):
    """The default balance policy on that data (no servo model)."""
    return fit_balance(balancing, balance_design(config))


def test_fitted_eq3_has_the_physical_signs(fitted):
    theta, theta_dot, x, x_dot, accel = fitted.coefficients
    assert x == x_dot == 0.0  # the default holds the hand-state terms at zero
    assert theta > 0.0  # upright is unstable: gravity speeds a tilted pendulum up
    assert 0.9 < theta_dot < 1.05  # velocity carries over a frame, little damping
    # The hand's effect dt/l (0.057 for l = 0.29): positive and of that size.
    assert 0.5 * FRAME_DT / ROBOT_LENGTH < accel < 1.5 * FRAME_DT / ROBOT_LENGTH


def test_fitted_eq3_theta_coefficient_is_physically_sensible(fitted):
    # dt * g / l = 0.56 for l = 0.29 (the paper's own fit, Eq. 3, is 0.47).
    assert 0.35 <= fitted.coefficients[0] <= 0.6


def test_fitted_balance_gain_stabilises_the_fitted_model(fitted):
    """Both gains, the catch's and (from 1 s after the take-over) the hold's, stabilise the
    fitted Eq. 3 with the signs of the paper's Eq. 5 gain (u = -K x)."""
    assert fitted.hold_gain is not None and fitted.hold_after_frames == 60
    for gain in (fitted.gain, fitted.hold_gain):
        assert closed_loop_radius(fitted.coefficients, gain) < 1.0
        np.testing.assert_array_equal(np.sign(gain), np.sign(PAPER_EQ5_K))


def test_fit_on_noise_free_balancing_recovers_the_pendulum(config, tmp_path, csv_writer):
    data = _balancing_data(config, tmp_path, csv_writer, noise=False)
    policy = fit_balance(data, balance_design(config))
    ideal = FRAME_DT * GRAVITY / robot_pendulum_length(config)
    assert policy.coefficients[0] == pytest.approx(ideal, rel=0.1)


def test_a_servo_that_does_what_it_is_told_leaves_the_eq5_gain_as_it_is():
    """balance_system with a[k] = u[k]: the same gain on the state, none on the servo's past."""
    plain = balance_gain(PAPER_EQ3, PAPER_EQ4_Q, PAPER_EQ4_R)
    exact = balance_gain(PAPER_EQ3, PAPER_EQ4_Q, PAPER_EQ4_R, np.array([0.0, 0.0, 1.0, 0.0]))
    assert exact.shape == (7,)
    np.testing.assert_allclose(exact[:4], plain, rtol=1e-6)
    np.testing.assert_allclose(exact[4:], 0.0, atol=1e-6)


def test_the_catch_takes_a_moving_hand_out_and_back():
    """catch_hand_response with the paper's Eq. 3 and Eq. 5: the hand starts where it was
    handed over, a hand moving at 1 m/s goes on out by 0.445 m before the catch brings it back
    (the pendulum is leaned to brake it), and after 4 s it is back near the centre; designed
    for a servo that does what it is told, the catch is the same."""
    plain = BalancePolicy(PAPER_EQ3, balance_gain(PAPER_EQ3, PAPER_EQ4_Q, PAPER_EQ4_R))
    response = catch_hand_response(plain, 240)
    assert response.shape == (240, 2)
    np.testing.assert_allclose(response[:2], [[1.0, 0.0], [1.0, FRAME_DT]], atol=1e-12)
    assert response[:, 1].max() == pytest.approx(0.445, abs=0.005)
    assert response[:, 1].min() >= 0.0  # out, then back: it does not swing past the centre
    np.testing.assert_allclose(response[-1], 0.0, atol=0.005)
    exact = np.array([0.0, 0.0, 1.0, 0.0])
    with_servo = BalancePolicy(PAPER_EQ3, balance_gain(PAPER_EQ3, PAPER_EQ4_Q, PAPER_EQ4_R,
                                                       exact), exact)
    np.testing.assert_allclose(catch_hand_response(with_servo, 240), response, atol=1e-9)


@pytest.fixture(scope="module")
def calibrated_job(tmp_path_factory):
    """The default job, seed 0, with the estimator's length calibrated whatever it comes out
    (no tolerance)."""
    from pipeline.config import compose
    from pipeline.steps.loop import run_trials

    config = compose(["seed=0", "tracking=off", "robot.estimator.calibrate_tolerance=0"])
    folder = tmp_path_factory.mktemp("calibrated")
    return folder, run_trials(config, folder)


def test_on_the_papers_robot_the_defaults_keep_the_papers_model_and_length(job, config):
    """The servo-aware design is on (7 gain entries from trial 2), but on the paper's robot
    the trials put the pendulum's length within the tolerance of the designer's 0.29 m, which
    stays, and Eq. 1 on the commands explains trial 1 about as well as on the encoders, so
    model.hand_from=auto keeps the paper's commands; trial 2 succeeds as in the paper."""
    from pipeline import io

    folder, summary = job
    model = io.read_json(folder / "trials" / "2" / "model.json")
    assert io.load_balance(folder / "trials" / "2" / "model.json").gain.shape == (7,)
    assert model["estimator_length_m"] == config.robot.estimator.length_m
    database = io.read_npz(folder / "trials" / "1" / "database.npz")
    assert str(database["hand_from"]) == "commands"
    on_commands, on_encoders = database["hand_residuals"]
    assert on_commands < config.model.auto_residual_ratio * on_encoders
    assert io.load_model(folder / "trials" / "2" / "model.json").servo is None
    assert summary["trials_to_success"] == 2


def test_the_servo_seen_in_a_trial_predicts_the_hand_and_changes_the_gain(calibrated_job):
    """fit_servo on the default job's trials: the hand follows on average (gain 1) and the
    model predicts its acceleration better than 'it does what it is told'; the trial 2
    balance policy, designed for it, carries it (7 entries)."""
    from pipeline import io
    from stages.fit.servo import fit_servo

    folder, summary = calibrated_job
    record = io.load_record(folder / "trials" / "1" / "record.npz")
    p1, p2, b0, b1 = fit_servo([record])
    assert (b0 + b1) / (1 - p1 - p2) == pytest.approx(1.0, abs=0.1)
    n = record.open_loop_frames
    u, a = record.commanded[:n], record.hand_accel[:n]
    predicted = p1 * a[1:-1] + p2 * a[:-2] + b0 * u[2:] + b1 * u[1:-1]
    assert np.sqrt(np.mean((a[2:] - predicted) ** 2)) < 0.5 * np.sqrt(np.mean((a - u) ** 2))
    policy = io.load_balance(folder / "trials" / "2" / "model.json")
    assert policy.gain.shape == (7,)
    np.testing.assert_allclose(policy.servo, fit_servo([record]))  # the servo it was designed for
    assert fit_servo([]) is None


def test_the_estimator_is_calibrated_on_the_trials(calibrated_job, config):
    """Trial 2's estimator pendulum: g dt / a2 of Eq. 1 on trial 1, near the robot's own
    (without the tolerance that keeps the designer's on this robot)."""
    from pipeline import io

    folder, _ = calibrated_job
    assert io.read_json(folder / "trials" / "1" / "model.json")["estimator_length_m"] == (
        config.robot.estimator.length_m)
    length = io.read_json(folder / "trials" / "2" / "model.json")["estimator_length_m"]
    assert length == pytest.approx(config.robot.pendulum.effective_length_m, rel=0.03)


@pytest.fixture(scope="module")
def through_servo_job(tmp_path_factory):
    """Seed 1 on the default robot with 0.035 s of servo lag, the default configuration."""
    from pipeline.config import compose
    from pipeline.steps.loop import run_trials

    config = compose(["seed=1", "tracking=off", "robot.servo.lag_s=0.035"])
    folder = tmp_path_factory.mktemp("through_servo")
    return folder, run_trials(config, folder)


def test_the_plan_through_the_identified_servo_swings_a_lagging_hand_up(through_servo_job,
                                                                         config):
    """model.hand_from = auto on a lagging hand: Eq. 1 on the commands leaves several times
    the residual it leaves on the encoders, so the database holds the hand's own
    accelerations, trial 2's model the servo identified on trial 1 (unit gain), and its plan
    succeeds within three trials (on the commanded accelerations the lag leaves Eq. 1
    undershooting every plan)."""
    from pipeline import io
    from stages.fit.rows import U_K

    folder, summary = through_servo_job
    record = io.load_record(folder / "trials" / "1" / "record.npz")
    database = io.read_npz(folder / "trials" / "1" / "database.npz")
    rows = database["rows"]
    frames = rows[:, 1].astype(int)
    assert str(database["hand_from"]) == "encoders"
    on_commands, on_encoders = database["hand_residuals"]
    assert on_commands > config.model.auto_residual_ratio * on_encoders
    np.testing.assert_array_equal(rows[:, U_K], record.hand_accel[frames])
    assert not np.allclose(rows[:, U_K], record.commanded[frames], atol=0.5)
    p1, p2, b0, b1 = io.load_model(folder / "trials" / "2" / "model.json").servo
    assert (b0 + b1) / (1 - p1 - p2) == pytest.approx(1.0, abs=0.1)
    # Succeeds on trial 2 here; a trial's margin keeps one CPU's outcome from being the test.
    assert summary["success"] and summary["trials_to_success"] <= 3, summary["trials"]


def delay_margin_frames(policy: BalancePolicy, gain: np.ndarray) -> float:
    """The delay (frames) the loop broken at the hand's command tolerates before it goes
    unstable: the smallest phase margin over its gain crossovers divided by their frequency."""
    a, b = balance_system(policy.coefficients, servo=policy.servo)
    w = np.linspace(1e-3, np.pi, 20000)  # rad per frame
    loop = np.array([(gain @ np.linalg.solve(np.exp(1j * f) * np.eye(a.shape[0]) - a, b))[0]
                     for f in w])
    crossings = np.flatnonzero(np.diff(np.sign(np.abs(loop) - 1.0)))
    return float(min(np.abs(np.angle(-loop[i])) / w[i] for i in crossings))


@pytest.fixture(scope="module")
def trial_policies(job, config, paper_config):
    """The seed-0 job's trial 2 balance policy (the default's), and the paper's for the same
    balancing data and servo."""
    from pipeline import io
    from pipeline.steps.fit import balance_policy

    folder, _ = job
    default = io.load_balance(folder / "trials" / "2" / "model.json")
    return default, balance_policy(paper_config, folder, default.servo)


def test_eq3_credits_the_hand_with_the_pendulums_motion(balancing, trial_policies):
    """The balancing hand's velocity follows the pendulum's, so the full Eq. 3 fit gives the
    hand's velocity a term several times the paper's own (0.0058); the paper's gain on that
    model expects a push to move the hand far less than it does on Eq. 3 without those terms,
    the pendulum as it feels the hand, and holding them at zero undoes it."""
    default, paper = trial_policies
    assert np.corrcoef(balancing.states[:, 1], balancing.states[:, 3])[0, 1] > 0.8
    assert paper.coefficients[3] > 4 * PAPER_EQ3[3]
    assert default.coefficients[2] == default.coefficients[3] == 0.0
    blind = round(0.12 / FRAME_DT)
    believed = np.abs(push_hand_response(paper, 300, blind, 120)).max()
    on_pendulum = BalancePolicy(default.coefficients, paper.gain, paper.servo)
    assert np.abs(push_hand_response(on_pendulum, 300, blind, 120)).max() > 1.3 * believed


def test_the_hold_weights_are_the_stiffest_that_keep_two_frames_of_delay_margin(
        balancing, trial_policies):
    """Hand weights 16 times the paper's keep at least 2 frames (1/30 s) of delay margin,
    64 times do not; after the catch the hold gain moves the hand at least a fifth less far
    per rad/s of a push, unseen for the camera's 0.12 s, than the catch's (the paper's)."""
    default, _ = trial_policies
    servo = default.servo
    margins = {}
    for factor in (1, 16, 64):
        design = BalanceDesign([1200.0, 25.0, 125.0 * factor, 50.0 * factor], 1.5, False)
        policy = fit_balance(balancing, design, servo)
        margins[factor] = delay_margin_frames(policy, policy.gain)
    assert margins[1] > margins[16] >= 2.0 > margins[64], margins
    np.testing.assert_allclose(default.hold_gain, fit_balance(balancing, BalanceDesign(
        [1200.0, 25.0, 2000.0, 800.0], 1.5, False), servo).gain, rtol=1e-6)
    blind = round(0.12 / FRAME_DT)
    held = np.abs(push_hand_response(default, 300, blind, 120)).max()
    caught = np.abs(push_hand_response(default, 300, blind, 0)).max()  # still the catch gain
    assert held < 0.8 * caught
    assert held < 0.25  # m per rad/s


def test_a_push_while_balancing_keeps_the_hand_inside_the_workspace(config, job, trial_policies):
    """The seed-0 job's successful trial run again on the MuJoCo robot with a push of 1 rad/s
    on theta_dot 2 s after the take-over: the default balance brings the pendulum back with
    the hand well inside the workspace (0.34 m of 0.5); the paper's, the same plan and noise,
    runs the hand into the workspace limit and loses the pendulum. (1.5 rad/s takes the
    default's hand to within 2 mm of the limit, 2 rad/s reaches it whatever the balance:
    docs/models.md, "A catch that holds a push".)"""
    import dataclasses

    from pipeline import io
    from pipeline.seeds import TRIAL_SEED, rng_for
    from pipeline.settings.execute import execution
    from pipeline.settings.robot import robot as robot_settings
    from pipeline.steps import layout
    from stages.evaluate.evaluation import balanced_at_end
    from stages.execute.trial import execute
    from stages.robot import DisturbanceSettings

    folder, summary = job
    k = summary["trials_to_success"]
    model = folder / layout.model(k)
    robot = robot_settings(config, io.load_estimator_length(model),
                           io.load_estimator_losses(model))
    robot = dataclasses.replace(robot, disturbance=DisturbanceSettings([2.0], [1.0]))
    plan = io.load_plan(folder / layout.plan(k))
    default, paper = trial_policies
    for policy, holds in ((default, True), (paper, False)):
        record = execute(robot, plan.accel, policy, execution(config),
                         rng_for(config, TRIAL_SEED, k))
        after = record.switch_frame + round(2.0 / FRAME_DT)
        peak = np.abs(record.true_states[after:, 2]).max()
        assert balanced_at_end(record, config.success.angle_rad) == holds, peak
        assert record.at_limit[after:].any() != holds, peak
        if holds:
            assert peak < 0.48, peak


def least_excursion(kick: float, blind_frames: int, accel_limit: float = 30.0,
                    length: float = 0.29, frames: int = 180) -> float:
    """The least peak |x| with which any hand motion within ±accel_limit brings the idealised
    pendulum (length m, linearised) back to rest upright with the hand at the centre, after a
    push of `kick` rad/s it does not react to for `blind_frames`: a linear program."""
    from scipy.linalg import expm
    from scipy.optimize import linprog

    continuous = np.zeros((5, 5))
    continuous[0, 1] = continuous[2, 3] = 1.0
    continuous[1, 0] = GRAVITY / length
    continuous[1, 4], continuous[3, 4] = 1.0 / length, 1.0  # theta'' = (g theta + a) / l
    step = expm(continuous * FRAME_DT)
    a, b = step[:4, :4], step[:4, 4]
    free = np.linalg.matrix_power(a, blind_frames) @ np.array([0.0, kick, 0.0, 0.0])
    # State k = a^k free + sum_j a^(k-1-j) b u_j; variables u_0..u_{n-1} and the peak z.
    powers = [np.eye(4)]
    for _ in range(frames):
        powers.append(a @ powers[-1])
    effect = np.zeros((frames + 1, 4, frames))
    for k in range(1, frames + 1):
        for j in range(k):
            effect[k, :, j] = powers[k - 1 - j] @ b
    position = np.hstack([effect[:, 2], -np.ones((frames + 1, 1))])
    hand = np.array([p @ free for p in powers])[:, 2]
    result = linprog(np.eye(frames + 1)[-1],
                     A_ub=np.vstack([position, position * [*([-1.0] * frames), 1.0]]),
                     b_ub=np.concatenate([-hand, hand]),
                     A_eq=np.hstack([effect[-1], np.zeros((4, 1))]),
                     b_eq=-(powers[-1] @ free),
                     bounds=[(-accel_limit, accel_limit)] * frames + [(0.0, None)])
    assert result.status == 0, result.message
    return float(result.fun)


def test_no_balance_holds_a_push_past_2_rad_s_in_the_workspace():
    """Seen only when the camera shows it (0.12 s, 7 frames), a push of 2 rad/s needs 0.36 m
    of the ±0.5 m workspace even from an ideal controller within the robot's ±30 m/s² and a hand
    that does what it is told, 2.5 rad/s 0.50 m and 3 rad/s 0.66 m; 3 frames later, about when
    the filter's velocity catches up with a push, 2 rad/s needs 0.55 m."""
    blind = round(0.12 / FRAME_DT)
    assert least_excursion(1.5, blind) == pytest.approx(0.244, abs=0.01)
    assert least_excursion(2.0, blind) == pytest.approx(0.360, abs=0.01)
    assert least_excursion(2.5, blind) > 0.49
    assert least_excursion(3.0, blind) > 0.6
    assert least_excursion(2.0, blind + 3) > 0.5
