"""The simulated robot (§3): a hand on a horizontal slider holding a pendulum, in MuJoCo.

Physics accessors with plain names live here, apart from the executor's task logic.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from pipeline.config import PROJECT_ROOT, RobotConfig
from pipeline.vocabulary import FRAME_DT, InputError

SLIDER, HINGE, ACTUATOR = "slider", "hinge", "hand_force"


def robot_mjcf(robot: RobotConfig) -> str:
    """MJCF of the robot built from the `robot` config.

    The hinge axis is -y so that positive theta tips the pendulum towards -x, which gives the
    paper's sign in Eq. 1 (+x_ddot cos(theta)/g). theta = qpos of the hinge, 0 upright.
    The hand is driven by a force actuator whose first-order filter is the servo's lag.
    """
    p, hand = robot.pendulum, robot.hand
    lag = robot.servo.lag_s
    # The actuator's force limit: by default twice what the hand's own acceleration limit needs.
    force = robot.servo.force_limit_n or 2.0 * hand.mass_kg * hand.accel_limit_m_s2
    dynamics = f'dyntype="filter" dynprm="{lag}"' if lag > 0 else 'dyntype="none"'
    return f"""<mujoco model="swingup_robot">
  <option timestep="{1.0 / robot.physics_hz!r}" integrator="implicitfast" gravity="0 0 -9.81"
          density="{p.air_density_kg_m3!r}"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    <body name="hand" pos="0 0 1">
      <joint name="{SLIDER}" type="slide" axis="1 0 0" limited="true"
             range="{-hand.workspace_m} {hand.workspace_m}" solreflimit="0.004 1"/>
      <geom name="hand" type="box" size="0.04 0.04 0.04" mass="{hand.mass_kg}"/>
      <body name="pendulum">
        <joint name="{HINGE}" type="hinge" axis="0 -1 0" damping="{p.damping_nms}"
               frictionloss="{p.frictionloss_nm}"/>
        <geom name="rod" type="cylinder" fromto="0 0 0 0 0 {p.rod_length_m}" size="0.004"
              mass="{p.rod_mass_kg}"/>
        <geom name="tip" type="sphere" pos="0 0 {p.rod_length_m}" size="{p.tip_radius_m}"
              mass="{max(p.tip_mass_kg, 1e-6)}"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="{ACTUATOR}" joint="{SLIDER}" {dynamics} gainprm="1" biasprm="0 0 0"
             forcelimited="true" forcerange="{-force} {force}"/>
  </actuator>
</mujoco>"""


class World:
    """A MuJoCo robot: physics accessors by plain name; no task logic."""

    def __init__(self, model: mujoco.MjModel, source: str = "robot MJCF") -> None:
        """Wrap a compiled model that has the slider, hinge and hand actuator (`source` names
        it in errors)."""
        self.model = model
        self.data = mujoco.MjData(model)
        names = {
            "joint": (mujoco.mjtObj.mjOBJ_JOINT, (SLIDER, HINGE)),
            "actuator": (mujoco.mjtObj.mjOBJ_ACTUATOR, (ACTUATOR,)),
        }
        ids = {}
        for kind, (obj, wanted) in names.items():
            for name in wanted:
                index = mujoco.mj_name2id(model, obj, name)
                if index < 0:
                    raise InputError(f"{source}: no {kind} named {name!r} (expected joints "
                                     f"{SLIDER!r}, {HINGE!r} and actuator {ACTUATOR!r})")
                ids[name] = index
        if not model.jnt_limited[ids[SLIDER]]:
            raise InputError(f"{source}: joint {SLIDER!r} is not limited (its range is the "
                             "hand's workspace)")
        steps = FRAME_DT / model.opt.timestep
        if abs(steps - round(steps)) > 1e-6:
            raise InputError(f"{source}: timestep {model.opt.timestep!r} s: expected 1/60 s "
                             "divided by a whole number")
        self._slider_q = model.jnt_qposadr[ids[SLIDER]]
        self._slider_v = model.jnt_dofadr[ids[SLIDER]]
        self._hinge_q = model.jnt_qposadr[ids[HINGE]]
        self._hinge_v = model.jnt_dofadr[ids[HINGE]]
        self._actuator = ids[ACTUATOR]
        self.workspace = float(model.jnt_range[ids[SLIDER]][1])
        self.substeps = int(round(FRAME_DT / model.opt.timestep))

    def addresses(self) -> tuple[int, int, int, int, int]:
        """Indices into qpos, qvel and ctrl for code that reads them every physics step:
        (slider qpos, slider qvel, hinge qpos, hinge qvel, hand actuator)."""
        return (int(self._slider_q), int(self._slider_v), int(self._hinge_q),
                int(self._hinge_v), int(self._actuator))

    def reset(self, theta: float = -np.pi) -> None:
        """Pendulum hanging at rest, hand at the centre."""
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self._hinge_q] = theta
        mujoco.mj_forward(self.model, self.data)

    def hand_position(self) -> float:
        """Hand position x [m]."""
        return float(self.data.qpos[self._slider_q])

    def hand_velocity(self) -> float:
        """Hand velocity x_dot [m/s]."""
        return float(self.data.qvel[self._slider_v])

    def pendulum_angle(self) -> float:
        """Pendulum angle theta [rad], 0 upright, unwrapped."""
        return float(self.data.qpos[self._hinge_q])

    def pendulum_velocity(self) -> float:
        """Pendulum angular velocity theta_dot [rad/s]."""
        return float(self.data.qvel[self._hinge_v])

    def state(self) -> np.ndarray:
        """The task state (theta, theta_dot, x, x_dot)."""
        return np.array([self.pendulum_angle(), self.pendulum_velocity(),
                         self.hand_position(), self.hand_velocity()])

    def set_hand_force(self, force: float) -> None:
        """Command the hand actuator (filtered by the servo's lag)."""
        self.data.ctrl[self._actuator] = force

    def step(self) -> None:
        """One physics step."""
        mujoco.mj_step(self.model, self.data)

    @property
    def timestep(self) -> float:
        """Physics timestep [s]."""
        return float(self.model.opt.timestep)

    def pendulum_effective_length(self) -> float:
        """I / (m l_c) of the pendulum body about the hinge, from the compiled model."""
        body = self.model.jnt_bodyid[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT,
                                                        HINGE)]
        mass = self.model.body_mass[body]
        com = np.linalg.norm(self.model.body_ipos[body])
        inertia_y = self.model.body_inertia[body][1]  # principal axes align with the rod
        return float((inertia_y + mass * com**2) / (mass * com))


def build_world(robot: RobotConfig) -> World:
    """Compile the robot's MJCF into a World: the user's file (`robot.mjcf_path`, relative to
    the project root) or the one built from the config."""
    if not robot.mjcf_path:
        return World(mujoco.MjModel.from_xml_string(robot_mjcf(robot)))
    path = Path(robot.mjcf_path)
    path = path if path.is_absolute() else PROJECT_ROOT / path
    try:
        model = mujoco.MjModel.from_xml_path(str(path))
    except ValueError as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else "unreadable"
        raise InputError(f"{path}: not a MuJoCo MJCF model ({first})") from None
    return World(model, str(path))
