"""The robot presets (conf/robot): each mismatch with Eq. 1 is what its config says it is."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from pipeline.config import compose
from stages.execute.mjcf import ACTUATOR
from stages.execute.world import build_world


def _hinge_drag(robot: str, speed: float) -> float:
    """The passive torque on the swinging pendulum (hanging, hand at rest) at `speed` rad/s,
    joint damping and friction left out."""
    world = build_world(compose([f"robot={robot}"]).robot)
    world.reset(-np.pi / 2)
    world.data.qvel[:] = [0.0, speed]
    mujoco.mj_forward(world.model, world.data)
    return float(world.data.qfrc_fluid[1])


def test_drag_preset_brakes_fast_swings_quadratically():
    """robot=drag: about 0.07 N m at 10 rad/s, a quarter of that at 5, nothing by default."""
    fast, slow = _hinge_drag("drag", 10.0), _hinge_drag("drag", 5.0)
    assert fast == pytest.approx(-0.072, rel=0.05)
    assert slow / fast == pytest.approx(0.25, rel=0.05)
    assert _hinge_drag("default", 10.0) == 0.0


@pytest.mark.parametrize(("robot", "limit"), [("saturating", 30.0), ("default", 90.0)])
def test_hand_actuator_force_limit(robot, limit):
    """robot=saturating: the hand's actuator saturates at 30 N (default: 2 x 1.5 kg x 30 m/s^2)."""
    world = build_world(compose([f"robot={robot}"]).robot)
    index = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_ACTUATOR, ACTUATOR)
    np.testing.assert_allclose(world.model.actuator_forcerange[index], [-limit, limit])
