"""A robot MJCF given by path (`robot.mjcf_path`): used as it is, refused clearly if unusable."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from pipeline.config import PROJECT_ROOT
from pipeline.steps import TRIAL_SEED, rng_for
from pipeline.vocabulary import InputError
from stages.execute import ExecutionSettings, execute
from stages.execute.world import build_world, robot_mjcf


def _trial(robot, demo, config):
    """The imitation trial on `robot` (open loop, no balance controller)."""
    settings = ExecutionSettings(capture_angle=0.5, capture_velocity=3.0, balance_s=1.0)
    return execute(robot, demo.swing_accel, None, settings, rng_for(config, TRIAL_SEED, 1))


def test_the_built_in_model_given_by_path_gives_the_same_trial(config, demo, tmp_path):
    path = tmp_path / "robot.xml"
    path.write_text(robot_mjcf(config.robot))
    from_file = _trial(replace(config.robot, mjcf_path=str(path)), demo, config)
    built_in = _trial(config.robot, demo, config)
    np.testing.assert_array_equal(from_file.true_states, built_in.true_states)


@pytest.mark.parametrize("remove, named", [
    ('name="hinge"', "'hinge'"),
    ('name="slider"', "'slider'"),
    ('name="hand_force"', "'hand_force'"),
])
def test_a_model_without_a_needed_joint_or_actuator_names_the_file_and_the_part(
        config, tmp_path, remove, named):
    path = tmp_path / "robot.xml"
    path.write_text(robot_mjcf(config.robot).replace(remove, 'name="other"'))
    with pytest.raises(InputError) as caught:
        build_world(replace(config.robot, mjcf_path=str(path)))
    message = str(caught.value)
    assert str(path) in message and named in message and "\n" not in message


def test_not_an_mjcf_file_is_refused_naming_it(config, tmp_path):
    path = tmp_path / "robot.xml"
    path.write_text("<mujoco><worldbody><body></mujoco>")
    with pytest.raises(InputError, match="not a MuJoCo MJCF model"):
        build_world(replace(config.robot, mjcf_path=str(path)))
    with pytest.raises(InputError, match="not a MuJoCo MJCF model"):
        build_world(replace(config.robot, mjcf_path=str(tmp_path / "missing.xml")))


def test_cli_refuses_a_bad_mjcf_before_anything_runs(config, tmp_path):
    path = tmp_path / "robot.xml"
    path.write_text(robot_mjcf(config.robot).replace('name="hinge"', 'name="elbow"'))
    result = subprocess.run(
        [sys.executable, "-m", "pipeline.run", f"hydra.run.dir={tmp_path}/job",
         f"robot.mjcf_path={path}", "tracking=off"],
        capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=300,
    )
    assert result.returncode == 2
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "'hinge'" in lines[0] and str(path) in lines[0]
    assert not (tmp_path / "job").exists()
