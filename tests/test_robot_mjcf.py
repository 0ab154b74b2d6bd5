"""A user's MuJoCo model (`robot=mjcf robot.path=FILE`): read, driven, refused if unusable."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from pipeline.config import compose
from pipeline.project import PROJECT_ROOT
from stages.errors import InputError
from stages.execute.mjcf import robot_mjcf
from stages.execute.settings import ExecutionSettings
from stages.execute.trial import execute
from stages.execute.world import build_world
from stages.vocabulary import FRAME_DT

MODELS = PROJECT_ROOT / "conf" / "robot" / "models"
CARTPOLE = ["robot=mjcf", "robot.path=conf/robot/models/cartpole.xml", "robot.hinge=hinge_1"]
SETTINGS = ExecutionSettings(capture_angle=0.5, capture_velocity=3.0, balance_s=1.0)


def _cartpole(tmp_path, old: str = "", new: str = "", actuator: str | None = None):
    """The cart-pole's robot config, its body file edited (`old` -> `new`) in a copy."""
    body = (MODELS / "cartpole_body.xml").read_text()
    assert old in body
    (tmp_path / "cartpole_body.xml").write_text(body.replace(old, new))
    top = (MODELS / "cartpole.xml").read_text()
    if actuator is not None:
        top = top.replace(top[top.index("<actuator>"):top.index("</actuator>") + 11], actuator)
    path = tmp_path / "cartpole.xml"
    path.write_text(top)
    return compose([*CARTPOLE, f"robot.path={path}"]).robot, path


def _tracking_error(robot, accel) -> float:
    """RMS deviation [m] of the hand from the path its commands ask for, open loop."""
    record = execute(robot, accel, None, SETTINGS, np.random.default_rng(0))
    velocity, reference = 0.0, [0.0]
    for u in record.commanded:
        reference.append(reference[-1] + FRAME_DT * velocity + 0.5 * FRAME_DT**2 * u)
        velocity += FRAME_DT * u
    return float(np.sqrt(np.mean((record.true_states[:, 2] - reference) ** 2)))


def test_a_cartpole_model_is_read_in_the_papers_convention():
    """Workspace, acceleration limit and pendulum from the model; theta = 0 upright with the
    paper's sign although the model's hinge axis is +y (theta = -q)."""
    world = build_world(compose(CARTPOLE).robot)
    assert world.workspace == 1.2 and world.sign == -1.0 and world.upright == 0.0
    assert world.accel_limit == pytest.approx(0.5 * 60.0 / 1.1)  # half of 60 N on 1.1 kg
    # A 0.6 m capsule of radius 0.02 m: I / (m l_c) a little over 2/3 of its length.
    assert world.pendulum_effective_length() == pytest.approx(0.41, abs=0.01)
    world.reset()
    assert world.pendulum_angle() == pytest.approx(-np.pi)
    world.data.qvel[world.addresses()[3]] = 1.0  # the pole turning about +y tips towards +x
    assert world.pendulum_velocity() == -1.0


@pytest.mark.parametrize("model", ["cartpole.xml", "cartpole_servo.xml"])
def test_the_hand_follows_commands_on_a_motor_and_on_a_position_servo(model):
    """Inverse dynamics on the model (motor) or around the servo's reference: about 1 mm."""
    robot = compose([*CARTPOLE, f"robot.path=conf/robot/models/{model}"]).robot
    t = np.arange(90) * FRAME_DT
    assert _tracking_error(robot, 8.0 * np.sin(2 * np.pi * 1.5 * t)) < 0.003


def test_the_built_robot_given_by_path_is_read_and_followed(config, demo, tmp_path):
    """The built model as a user's file: its limits read back (the acceleration limit half of
    its 90 N on 1.65 kg), the demonstrated hand motion followed within its servo lag's
    millimetre or so, as closely as the built robot's own servo does."""
    path = tmp_path / "robot.xml"
    path.write_text(robot_mjcf(config.robot))
    from_file = compose(["robot=mjcf", f"robot.path={path}"]).robot
    world = build_world(from_file)
    assert world.workspace == config.robot.hand.workspace_m
    assert world.accel_limit == pytest.approx(0.5 * 90.0 / 1.65)
    assert world.pendulum_effective_length() == pytest.approx(0.29, rel=0.01)
    error = _tracking_error(from_file, demo.swing_accel)  # closer than the built robot's
    assert error < 0.003 and error < _tracking_error(config.robot, demo.swing_accel)


RAIL_MOTOR = '<actuator><motor joint="rail" ctrlrange="-1 1"/></actuator>'


@pytest.mark.parametrize("old, new, actuator, named", [
    ('name="hinge_1"', 'name="elbow"', None, "no joint named 'hinge_1'"),
    ('name="slider"', 'name="rail"', RAIL_MOTOR, "no joint named 'slider'"),
    ('axis="0 1 0"', 'axis="1 0 0"', None, "not perpendicular"),
    ('axis="0 1 0"', 'axis="0 0 1"', None, "not perpendicular"),
    ('range="-1.2 1.2"', 'range="0.1 1.2"', None, "contain 0"),
])
def test_an_unusable_model_names_the_file_and_the_part(tmp_path, old, new, actuator, named):
    robot, path = _cartpole(tmp_path, old, new, actuator)
    with pytest.raises(InputError) as caught:
        build_world(robot)
    message = str(caught.value)
    assert str(path) in message and named in message and "\n" not in message


@pytest.mark.parametrize("actuator, named", [
    ("", "no actuator on joint 'slider'"),
    ('<actuator><motor joint="hinge_1"/></actuator>', "no actuator on joint 'slider'"),
    ('<actuator><motor name="a" joint="slider"/><motor name="b" joint="slider"/></actuator>',
     "name one with robot.actuator"),
    ('<actuator><motor joint="slider"/></actuator>', "set robot.hand.accel_limit_m_s2"),
    ('<actuator><intvelocity joint="slider" actrange="-1 1"/></actuator>', "no integrator"),
])
def test_a_model_without_a_usable_slider_actuator_is_refused(tmp_path, actuator, named):
    robot, path = _cartpole(tmp_path, actuator=actuator)
    with pytest.raises(InputError) as caught:
        build_world(robot)
    assert str(path) in str(caught.value) and named in str(caught.value)


def test_not_an_mjcf_file_is_refused_naming_it(tmp_path):
    path = tmp_path / "robot.xml"
    path.write_text("<mujoco><worldbody><body></mujoco>")
    for bad, said in ((path, "not a MuJoCo MJCF model"),
                      (tmp_path / "missing.xml", "cannot read the MJCF model")):
        with pytest.raises(InputError, match=f"{bad}: {said}"):
            build_world(compose(["robot=mjcf", f"robot.path={bad}"]).robot)


def test_the_model_file_must_be_given_and_null_limits_need_it():
    with pytest.raises(InputError, match="robot.path"):
        compose(["robot=mjcf"])
    with pytest.raises(InputError, match="robot.hand.workspace_m"):
        compose(["robot.hand.workspace_m=null"])


def test_cli_refuses_a_bad_model_before_anything_runs(tmp_path):
    robot, path = _cartpole(tmp_path, 'name="hinge_1"', 'name="elbow"')
    result = subprocess.run(
        [sys.executable, "-m", "pipeline.run", f"hydra.run.dir={tmp_path}/job", *CARTPOLE,
         f"robot.path={path}", "tracking=off"],
        capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=300,
    )
    assert result.returncode == 2
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "'hinge_1'" in lines[0] and str(path) in lines[0]
    assert not (tmp_path / "job").exists()


def test_a_sweep_over_model_files_is_checked_with_each_file(tmp_path, capsys):
    """preflight of `robot=mjcf robot.path=A,B`: the joint names given once go with each swept
    file; a file lacking them is refused naming it, before any job."""
    from pipeline.run import preflight

    models = "conf/robot/models/cartpole.xml,conf/robot/models/cartpole_servo.xml"
    sweep = ["-m", "robot=mjcf", "robot.hinge=hinge_1", "seed=0,1"]
    assert preflight([*sweep, f"robot.path={models}"]) is None
    _, path = _cartpole(tmp_path, 'name="hinge_1"', 'name="elbow"')
    with pytest.raises(SystemExit) as caught:
        preflight([*sweep, f"robot.path={models},{path}"])
    assert caught.value.code == 2
    lines = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(lines) == 1 and "'hinge_1'" in lines[0] and str(path) in lines[0]


def test_a_multirun_over_model_files_runs_each(tmp_path):
    """`python -m pipeline.run -m robot=mjcf robot.path=A,B ...`: one job per model file (the
    multirun's start had refused the base config, which has no file without the sweep's)."""
    import json

    models = "conf/robot/models/cartpole.xml,conf/robot/models/cartpole_servo.xml"
    result = subprocess.run(
        [sys.executable, "-m", "pipeline.run", "-m", f"hydra.sweep.dir={tmp_path}/sweep",
         "robot=mjcf", "robot.hinge=hinge_1", f"robot.path={models}", "demo.rescale=true",
         "trials.max=1", "tracking=off"],
        capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=600,
    )
    assert result.returncode == 0, result.stderr
    summaries = [json.loads(p.read_text()) for p in (tmp_path / "sweep").rglob("summary.json")]
    assert sorted(s["config"]["robot"]["path"] for s in summaries) == sorted(models.split(","))


def test_the_built_robot_is_unchanged_by_its_model_reading(config):
    """theta is the built model's qpos itself (sign 1, upright 0): the default's numbers stay."""
    world = build_world(config.robot)
    assert (world.sign, world.upright) == (1.0, 0.0)
    assert world.accel_limit == config.robot.hand.accel_limit_m_s2


def test_the_cartpole_learns_to_swing_up_from_the_rescaled_demonstration(tmp_path):
    """The whole pipeline on the cart-pole model, the 0.18 m demonstration rescaled to its
    0.41 m pole: the default balance holds seed 2's imitation; the paper's catches it and
    loses it, and Eq. 1 fitted on it is the robot's pendulum (alpha2 = dt g / l = 0.40, not the
    demonstrator's 0.91)."""
    from pipeline.steps.loop import run_trials

    overrides = [*CARTPOLE, "seed=2", "tracking=off", "demo.rescale=true"]
    summary = run_trials(compose(overrides), tmp_path / "default")
    assert summary["trials_to_success"] == 1, summary["trials"]
    summary = run_trials(compose([*overrides, "balance=paper"]), tmp_path / "paper")
    assert summary["trials"][0]["outcome"] == "caught_then_lost", summary["trials"]
    assert summary["success"] and summary["trials_to_success"] <= 3, summary["trials"]
    alpha2 = summary["trials"][1]["alpha2"]
    assert alpha2 == pytest.approx(FRAME_DT * 9.81 / 0.4095, rel=0.03)
