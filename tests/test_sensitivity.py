"""The sensitivity benchmark (`python -m pipeline.robustness mode=sensitivity`): one-at-a-time
plants, the disturbance's kick in a real MuJoCo trial, the files the CLI writes and the input
it refuses."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from pipeline import io
from pipeline.config import StudyMode, compose, compose_robustness
from pipeline.plants import apply_plant
from pipeline.robustness import main
from pipeline.seeds import TRIAL_SEED, rng_for
from pipeline.sensitivity import DISTURBANCE, nominal_plant, one_at_a_time
from pipeline.settings.execute import execution as execution_settings
from pipeline.settings.robot import robot as robot_settings
from pipeline.steps import layout
from pipeline.study import CEM
from stages.errors import InputError
from stages.evaluate.evaluation import balanced_at_end
from stages.execute.trial import execute, frame_kicks, kick_schedule
from stages.robot import DisturbanceSettings
from stages.vocabulary import FRAME_DT

# Issue 11: each criterion's values span at least these (and at least 7 values).
REQUIRED = {"length_scale": (0.5, 1.5), "tip_mass_scale": (0.5, 1.5),
            "friction_scale": (0.0, 3.0), "damping_scale": (0.0, 3.0),
            "hand_mass_scale": (0.5, 1.5), "servo_lag_s": (0.0, 0.04),
            "vision_delay_s": (0.06, 0.18), "vision_noise_scale": (0.5, 3.0),
            "kick_rad_s": (0.5, 3.0)}
# Every criterion but one, without values: a benchmark of that one only.
ONLY = {name: [f"sensitivity.values.{other}=[]" for other in REQUIRED if other != name]
        for name in REQUIRED}


def physical(robot) -> dict[str, float]:
    """The robot values a plant may change."""
    p, v = robot.pendulum, robot.vision
    return {"length_scale": p.rod_length_m, "tip_mass_scale": p.tip_mass_kg,
            "friction_scale": p.frictionloss_nm, "damping_scale": p.damping_nms,
            "hand_mass_scale": robot.hand.mass_kg, "servo_lag_s": robot.servo.lag_s,
            "vision_delay_s": v.delay_s, "vision_noise_scale": v.angle_noise_rad,
            "position_noise": v.position_noise_m}


def test_the_grids_span_the_required_ranges():
    """At least 7 values per criterion over at least issue 11's span, 2 seeds; draws default."""
    study = compose_robustness()
    assert study.mode == StudyMode.draws
    assert study.sensitivity.seeds == 2
    values = dict(study.sensitivity.values.as_items())
    assert set(values) == set(REQUIRED)
    for name, (low, high) in REQUIRED.items():
        assert len(set(values[name])) >= 7, name
        assert min(values[name]) <= low and max(values[name]) >= high, name


def test_one_at_a_time_plants_vary_exactly_one_parameter(config):
    """Each job's robot differs from the nominal in its criterion's value only; the learner's
    assumptions (estimator, servo feed-forward mass) stay; the nominal plant is the robot."""
    study = compose_robustness(["mode=sensitivity"])
    jobs = one_at_a_time(study, config)
    assert len(jobs) == sum(len(v) for _, v in study.sensitivity.values.as_items()) * 2
    assert len({p.index for _, _, p in jobs}) == len(jobs)
    nominal = apply_plant(config, nominal_plant(config, 0, 2.0)).robot
    hand_mass = config.robot.hand.mass_kg
    assert nominal == dataclasses.replace(config.robot, servo=dataclasses.replace(
        config.robot.servo, feedforward_mass_kg=hand_mass))
    base = physical(nominal)
    for criterion, value, plant in jobs:
        assert plant.seed in (0, 1)
        robot = apply_plant(config, plant).robot
        changed = {k for k, v in physical(robot).items() if not math.isclose(v, base[k])}
        if criterion == "vision_noise_scale":
            changed.discard("position_noise")  # both noises are the one scale
        nominal_value = getattr(nominal_plant(config, 0, 2.0), criterion)
        expected = set() if criterion == DISTURBANCE or value == nominal_value else {criterion}
        assert changed == expected, (criterion, value)
        assert robot.estimator == config.robot.estimator
        assert robot.servo.feedforward_mass_kg == hand_mass
        assert robot.disturbance == config.robot.disturbance  # the learner learns unpushed
        kick = DisturbanceSettings([2.0], [value]) if criterion == DISTURBANCE else None
        assert plant.disturbance() == kick


@pytest.fixture(scope="module")
def caught(config, job):
    """The seed-0 job's successful trial: its number, plan, balance policy and the robot's
    settings as that trial ran them (the estimator's calibrated length and losses)."""
    folder, summary = job
    k = summary["trials_to_success"]
    assert k is not None, summary["trials"]
    model = folder / layout.model(k)
    robot = robot_settings(config, io.load_estimator_length(model),
                           io.load_estimator_losses(model))
    return k, io.load_plan(folder / layout.plan(k)), io.load_balance(model), robot


def pushed(config, caught, times: list[float], kicks: list[float]):
    """The successful trial executed again with robot.disturbance (times, kicks)."""
    k, plan, balance, robot = caught
    robot = dataclasses.replace(robot, disturbance=DisturbanceSettings(times, kicks))
    return execute(robot, plan.accel, balance, execution_settings(config),
                   rng_for(config, TRIAL_SEED, k))


def test_an_empty_disturbance_changes_nothing(config, job, caught):
    """With no kick (or a zero one, or one after the trial's end) the record is the job's."""
    k = caught[0]
    written = io.load_record(job[0] / layout.record(k))
    for times, kicks in (([], []), ([1.0], [0.0]), ([60.0], [3.0])):
        record = pushed(config, caught, times, kicks)
        for name in ("true_states", "estimated", "commanded", "mode"):
            assert np.array_equal(getattr(record, name), getattr(written, name)), (times, name)


def test_a_kick_jumps_the_pendulums_velocity_at_its_time(config, caught):
    """A 2 rad/s kick 1 s after the take-over: the records agree up to that frame, and one
    frame later theta_dot is about 2 rad/s higher (the kick, plus a frame of its effect)."""
    plain = pushed(config, caught, [], [])
    kicked = pushed(config, caught, [1.0], [2.0])
    assert kicked.switch_frame == plain.switch_frame >= 0
    at = kicked.switch_frame + round(1.0 / FRAME_DT)
    assert np.array_equal(kicked.true_states[: at + 1], plain.true_states[: at + 1])
    jump = kicked.true_states[at + 1, 1] - plain.true_states[at + 1, 1]
    assert jump == pytest.approx(2.0, abs=0.1)
    assert np.abs(kicked.true_states[at + 1:, 0] - plain.true_states[at + 1:, 0]).max() > 0.05


def test_balanced_at_the_end_means_never_fallen_and_upright_at_the_end(config, caught):
    """The job's success counts; so does a 1 rad excursion after the catch that comes back;
    not a loop caught again, an end outside the success angle, or the hand at the limit."""
    record = pushed(config, caught, [], [])
    angle = config.success.angle_rad
    assert balanced_at_end(record, angle)
    start, n = record.switch_frame + 60, record.true_states.shape[0]

    def with_theta(path: np.ndarray):
        """The record with theta replaced from 1 s after the take-over on."""
        states = record.true_states.copy()
        states[start:, 0] = path
        return dataclasses.replace(record, true_states=states)

    bump = np.sin(np.linspace(0, np.pi, n - start)) ** 2  # 0 -> 1 -> 0
    assert balanced_at_end(with_theta(1.0 * bump), angle)
    assert not balanced_at_end(with_theta(np.minimum(2 * np.pi * bump * 2, 2 * np.pi)), angle)
    assert not balanced_at_end(with_theta(np.linspace(0, 0.5, n - start)), angle)
    at_limit = record.at_limit.copy()
    at_limit[-5] = True
    assert not balanced_at_end(dataclasses.replace(record, at_limit=at_limit), angle)
    assert not balanced_at_end(dataclasses.replace(record, switch_frame=-1), angle)


def test_a_kick_lands_on_the_first_physics_step_at_or_after_its_time():
    """Steps counted from the trial's start; a time on a step's start is that step."""
    h = 1 / 600
    schedule = kick_schedule(DisturbanceSettings([0.0049, 0.005, 0.0051], [1.0, 2.0, 4.0]),
                             first_step=100, timestep=h, sign=-1.0)
    assert schedule == {103: -3.0, 104: -4.0}
    assert frame_kicks(schedule, 10, 10) == {4: -3.0, 5: -4.0}
    assert frame_kicks(schedule, 11, 10) == {}


def test_bad_disturbance_values_are_refused_naming_the_field():
    """A kick without its time, a negative time: one line naming the field."""
    for overrides, named in (
            (["robot.disturbance.kicks_rad_s=[1.0]"], "robot.disturbance.kicks_rad_s"),
            (["robot.disturbance.times_s=[-1.0]", "robot.disturbance.kicks_rad_s=[1.0]"],
             "robot.disturbance.times_s[0]")):
        with pytest.raises(InputError) as caught:
            compose(overrides)
        assert named in str(caught.value) and "\n" not in str(caught.value)


def test_a_tiny_benchmark_writes_its_files(tmp_path, capsys):
    """The disturbance criterion, two kicks, one seed, two trials: json, md and png."""
    out = tmp_path / "sensitivity"
    main(["mode=sensitivity", "trials=2", "n_jobs=1", "sensitivity.seeds=1",
          "sensitivity.values.kick_rad_s=[0.5,3.0]", *ONLY[DISTURBANCE], "--out", str(out)])
    assert sorted(p.name for p in out.iterdir()) == ["sensitivity.json", "sensitivity.md",
                                                     "sensitivity.png"]
    results = json.loads((out / "sensitivity.json").read_text())
    assert results["methods"] == ["default", CEM]
    assert [(j["criterion"], j["value"], j["seed"]) for j in results["jobs"]] == [
        (DISTURBANCE, 0.5, 0), (DISTURBANCE, 3.0, 0)]
    for job in results["jobs"]:
        for method in results["methods"]:
            run = job["methods"][method]
            assert 1 <= len(run["trials"]) <= 2
            # Pushed only where there was a success to push.
            assert (run["disturbed_balanced_at_end"] is None) == (run["trials_to_success"]
                                                                   is None)
    fractions = results["summary"]["default"]["fractions"]
    assert set(fractions) == {DISTURBANCE}
    assert results["summary"]["default"]["score"] == fractions[DISTURBANCE]
    text = (out / "sensitivity.md").read_text()
    assert "**score**" in text and "sensitivity.png" in text and "kick_rad_s | 3" in text
    assert "default: score" in capsys.readouterr().out


@pytest.mark.parametrize("overrides, named", [
    (["mode=bogus"], "mode"),
    (["mode=sensitivity", "sensitivity.seeds=0"], "sensitivity.seeds"),
    (["mode=sensitivity", "sensitivity.values.length_scale=[0.0,1.0]"],
     "sensitivity.values.length_scale[0]"),
    (["mode=sensitivity", "sensitivity.values.kick_rad_s=[]", *ONLY[DISTURBANCE]],
     "sensitivity.values"),
])
def test_bad_benchmark_values_exit_2_with_one_line(overrides, named, tmp_path, capsys):
    """A bad value of the benchmark: exit status 2, one line naming it, nothing written."""
    out = tmp_path / "sensitivity"
    with pytest.raises(SystemExit) as stopped:
        main([*overrides, "--out", str(out)])
    assert stopped.value.code == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and named in error, error
    assert not list(tmp_path.iterdir())
