"""The simulated robot (§3): a hand on a horizontal slider holding a pendulum, in MuJoCo.

Physics accessors with plain names live here, apart from the executor's task logic. The robot is
the model built from the `robot` config, or a user's MJCF file (`robot.path`) of a pole on a
horizontally moving base, with its slide joint, hinge and slider actuator named in the config;
its workspace, force limits and pendulum length are read from the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from stages.errors import InputError
from stages.execute.mjcf import ACTUATOR, HINGE, SLIDER, robot_mjcf
from stages.robot import RobotSettings
from stages.vocabulary import FRAME_DT, GRAVITY

# Axes within this of perpendicular (cosine) count as perpendicular: about 0.06 degrees.
AXIS_TOLERANCE = 1e-3
# The hand's acceleration limit derived from a model: this fraction of what the actuator's
# largest force gives the whole moving mass, the rest left for the pendulum's reaction and the
# servo's corrections (the built robot's actuator has twice what its limit needs, too).
FORCE_SHARE = 0.5


@dataclass(frozen=True)
class Drive:
    """The slider's actuator as MuJoCo computes its force (an affine actuator):

    force = (gain[0] + gain[1] L + gain[2] V) act + bias[0] + bias[1] L + bias[2] V, with
    L = gear q and V = gear q_dot the actuator's length and velocity and act the control (or
    its first-order filter); the slider gets gear * force. A position servo has a bias on L
    (bias[1] = -kp): it corrects position errors itself.
    """

    index: int
    gear: float
    gain: tuple[float, float, float]
    bias: tuple[float, float, float]

    @property
    def servo(self) -> bool:
        """Whether the actuator feeds back position (a position servo)."""
        return self.bias[1] != 0.0

    def control(self, force: float, position: float, velocity: float, reference: float,
                reference_velocity: float) -> float:
        """The control for which the slider gets `force` at (position, velocity).

        A position servo's own feedback is evaluated at the reference, so that it corrects
        the hand's deviation from the reference on top of `force`.
        """
        g, (g0, g1, g2), (b0, b1, b2) = self.gear, self.gain, self.bias
        gain = g0 + g * (g1 * position + g2 * velocity)
        return (force / g - b0 - g * (b1 * reference + b2 * reference_velocity)) / gain


# MuJoCo's actuator types that `Drive` describes (as the model's integer codes).
AFFINE_GAINS = (int(mujoco.mjtGain.mjGAIN_FIXED), int(mujoco.mjtGain.mjGAIN_AFFINE))
AFFINE_BIASES = (int(mujoco.mjtBias.mjBIAS_NONE), int(mujoco.mjtBias.mjBIAS_AFFINE))
INSTANT_OR_LAGGED = (int(mujoco.mjtDyn.mjDYN_NONE), int(mujoco.mjtDyn.mjDYN_FILTER),
                     int(mujoco.mjtDyn.mjDYN_FILTEREXACT))


class World:
    """A MuJoCo robot: physics accessors by plain name; no task logic.

    theta is the paper's angle (§2): 0 upright, positive tipping the pendulum towards -x (the
    sign of Eq. 1); the model's hinge angle q maps to it as theta = sign (q - upright).
    """

    def __init__(self, model: mujoco.MjModel, source: str = "robot MJCF", slider: str = SLIDER,
                 hinge: str = HINGE, actuator: str | None = ACTUATOR,
                 workspace: float | None = None, accel_limit: float | None = None) -> None:
        """Wrap a compiled model with its slide joint, hinge and the slider's actuator.

        The joints are `slider` and `hinge`, the actuator `actuator` (or None: the only one on
        the slider); `source` names the model in errors. The workspace and acceleration limit
        default to the model's (see `FORCE_SHARE`).
        """
        self.model, self.source = model, source
        # The executor steps whole 60 Hz frames: a step that does not divide the frame is
        # replaced (`frame_timestep`), the model's integrator kept.
        self.model_timestep = float(model.opt.timestep)
        if not self.model_timestep > 0.0:
            raise self._error(f"timestep {self.model_timestep:g} s: expected a positive one")
        model.opt.timestep = frame_timestep(self.model_timestep)
        self.data = mujoco.MjData(model)
        slider_id = self._joint(slider, mujoco.mjtJoint.mjJNT_SLIDE, "slide")
        hinge_id = self._joint(hinge, mujoco.mjtJoint.mjJNT_HINGE, "hinge")
        if model.nv != 2:
            raise self._error(f"{model.nv} degrees of freedom, expected 2: the slider {slider!r} "
                              f"and the hinge {hinge!r} only")
        if not model.jnt_limited[slider_id]:
            raise self._error(f"joint {slider!r} is not limited (its range is the hand's "
                              "workspace)")
        low, high = (float(v) for v in model.jnt_range[slider_id])
        if not low < 0.0 < high:
            raise self._error(f"joint {slider!r} range [{low:g}, {high:g}]: expected it to "
                              "contain 0, where the hand starts")
        if model.jnt_limited[hinge_id]:
            raise self._error(f"joint {hinge!r} is limited: expected a hinge that turns freely")
        self._slider_q = model.jnt_qposadr[slider_id]
        self._slider_v = model.jnt_dofadr[slider_id]
        self._hinge_q = model.jnt_qposadr[hinge_id]
        self._hinge_v = model.jnt_dofadr[hinge_id]
        self._actuator = self._slider_actuator(actuator, slider_id, slider)
        self.drive = self._drive(self._actuator)
        self.sign, self.upright = self._angle_convention(slider_id, hinge_id, slider, hinge)
        self.range = min(-low, high)
        if workspace is not None and workspace > self.range:
            raise self._error(f"robot.hand.workspace_m = {workspace!r} m is beyond joint "
                              f"{slider!r}'s range ±{self.range:g} m")
        self.workspace = self.range if workspace is None else float(workspace)
        (moving_mass, coupling), (_, inertia) = self._upright_mass_matrix()
        self._effective_length = float(inertia / abs(coupling))
        self.moving_mass = float(moving_mass)
        self.force_limit = self._force_limit()  # None for a model whose force is unbounded
        self.accel_limit = (self._derived_accel_limit() if accel_limit is None
                            else float(accel_limit))
        self.substeps = int(round(FRAME_DT / model.opt.timestep))

    @property
    def timestep_note(self) -> str | None:
        """One line saying that the model's timestep was replaced, or None where it was kept."""
        if self.timestep == self.model_timestep:
            return None
        return (f"{self.source}: timestep {self.model_timestep:g} s replaced by "
                f"1/{60 * self.substeps} s ({self.timestep:.6f} s), the longest step not above "
                "it that divides the 60 Hz frame (its integrator kept)")

    def _error(self, problem: str) -> InputError:
        """A refusal naming the model's file."""
        return InputError(f"{self.source}: {problem}")

    def _joint(self, name: str, kind: int, kind_name: str) -> int:
        """The id of the joint `name`, which must be of type `kind`."""
        index = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if index < 0:
            raise self._error(f"no joint named {name!r} (expected a {kind_name} joint "
                              f"{name!r}: robot.slider and robot.hinge name them)")
        if int(self.model.jnt_type[index]) != int(kind):
            raise self._error(f"joint {name!r} is not a {kind_name} joint")
        return int(index)

    def _slider_actuator(self, name: str | None, slider_id: int, slider: str) -> int:
        """The actuator driving the slider: the one named, or the only one on the slider."""
        model = self.model
        on_slider = [i for i in range(model.nu)
                     if int(model.actuator_trntype[i]) == int(mujoco.mjtTrn.mjTRN_JOINT)
                     and model.actuator_trnid[i, 0] == slider_id]
        if name is not None:
            index = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
            if index < 0:
                raise self._error(f"no actuator named {name!r} (expected actuator {name!r} on "
                                  f"joint {slider!r})")
            if index not in on_slider:
                raise self._error(f"actuator {name!r} does not drive joint {slider!r}")
            return int(index)
        if not on_slider:
            raise self._error(f"no actuator on joint {slider!r} (expected a motor, position or "
                              "general actuator with joint=" + repr(slider) + ")")
        if len(on_slider) > 1:
            names = ", ".join(repr(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, i))
                              for i in on_slider)
            raise self._error(f"several actuators on joint {slider!r} ({names}): name one with "
                              "robot.actuator")
        return on_slider[0]

    def _drive(self, index: int) -> Drive:
        """The actuator's force law, if `Drive` describes it."""
        model = self.model
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, index) or f"#{index}"
        if (int(model.actuator_gaintype[index]) not in AFFINE_GAINS
                or int(model.actuator_biastype[index]) not in AFFINE_BIASES
                or int(model.actuator_dyntype[index]) not in INSTANT_OR_LAGGED):
            raise self._error(f"actuator {name!r}: expected a motor, position servo or general "
                              "actuator with fixed or affine gain and bias, no integrator")
        gain = tuple(float(v) for v in model.actuator_gainprm[index, :3])
        if int(model.actuator_gaintype[index]) == AFFINE_GAINS[0]:
            gain = (gain[0], 0.0, 0.0)
        bias = tuple(float(v) for v in model.actuator_biasprm[index, :3])
        if int(model.actuator_biastype[index]) == AFFINE_BIASES[0]:
            bias = (0.0, 0.0, 0.0)
        gear = float(model.actuator_gear[index, 0])
        if gain[0] == 0.0 or gear == 0.0:
            raise self._error(f"actuator {name!r} has zero gain or gear: it cannot move the hand")
        return Drive(index=index, gear=gear, gain=gain, bias=bias)

    def _angle_convention(self, slider_id: int, hinge_id: int, slider: str,
                          hinge: str) -> tuple[float, float]:
        """(sign, upright) of theta = sign (q - upright), from the model's geometry.

        Refuses a slider that is not horizontal and a hinge whose axis is not horizontal and
        perpendicular to the slider (the pendulum must swing in the slider's vertical plane).
        """
        model, data = self.model, self.data
        gravity = np.asarray(model.opt.gravity, dtype=float)
        if abs(np.linalg.norm(gravity) - GRAVITY) > 1e-3 * GRAVITY:
            raise self._error(f"gravity {' '.join(f'{g:g}' for g in gravity)}: expected "
                              f"{GRAVITY} m/s^2 (Eq. 1's g)")
        mujoco.mj_resetData(model, data)
        mujoco.mj_forward(model, data)
        up = -gravity / np.linalg.norm(gravity)
        along, axis = data.xaxis[slider_id].copy(), data.xaxis[hinge_id].copy()
        if abs(along @ up) > AXIS_TOLERANCE:
            raise self._error(f"joint {slider!r} axis {_vector(along)} is not horizontal")
        if abs(axis @ along) > AXIS_TOLERANCE or abs(axis @ up) > AXIS_TOLERANCE:
            raise self._error(f"joint {hinge!r} axis {_vector(axis)} is not perpendicular to "
                              f"the slider {slider!r} axis {_vector(along)} and horizontal")
        body = model.jnt_bodyid[hinge_id]
        carried = body
        while carried > 0 and carried != model.jnt_bodyid[slider_id]:
            carried = model.body_parentid[carried]
        if carried != model.jnt_bodyid[slider_id]:
            raise self._error(f"joint {hinge!r} is not on a body that joint {slider!r} moves")
        arm = data.subtree_com[body] - data.xanchor[hinge_id]
        arm -= (arm @ axis) * axis
        if np.linalg.norm(arm) < 1e-6:
            raise self._error(f"the pendulum's centre of mass is on the axis of joint {hinge!r}")
        # Turning by q about the axis turns the arm by q: upright is where it points up.
        tilt = math.atan2(float(axis @ np.cross(up, arm)), float(up @ arm))
        upright = float(data.qpos[self._hinge_q]) - tilt
        # Positive theta tips the top towards -x: the arm's motion d arm / d q = axis x arm.
        sign = -1.0 if float(np.cross(axis, up) @ along) > 0.0 else 1.0
        return sign, upright

    def _derived_accel_limit(self) -> float:
        """`FORCE_SHARE` of the acceleration the actuator's force limit gives the moving mass."""
        if self.force_limit is None:
            index = self._actuator
            name = (mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, index)
                    or f"#{index}")
            raise self._error(f"actuator {name!r} has no force or control limit that bounds the "
                              "hand's force both ways: set robot.hand.accel_limit_m_s2")
        return float(FORCE_SHARE * self.force_limit / self.moving_mass)

    def _force_limit(self) -> float | None:
        """The largest force [N] the actuator gives the slider both ways (None: unbounded)."""
        model, index = self.model, self._actuator
        gear, drive = abs(self.drive.gear), self.drive
        limits = []
        if model.actuator_forcelimited[index]:
            low, high = model.actuator_forcerange[index]
            limits.append(gear * min(-low, high))
        slider_joint = model.actuator_trnid[index, 0]
        if model.jnt_actfrclimited[slider_joint]:
            low, high = model.jnt_actfrcrange[slider_joint]
            limits.append(min(-low, high))
        plain = drive.gain[1:] == (0.0, 0.0) and drive.bias[1:] == (0.0, 0.0)
        if model.actuator_ctrllimited[index] and plain:
            low, high = sorted(drive.gain[0] * v + drive.bias[0]
                               for v in model.actuator_ctrlrange[index])
            limits.append(gear * min(-low, high))
        return float(min(limits)) if limits and min(limits) > 0.0 else None

    def addresses(self) -> tuple[int, int, int, int, int]:
        """Indices into qpos, qvel and ctrl for code that reads them every physics step.

        In order: slider qpos, slider qvel, hinge qpos, hinge qvel, hand actuator.
        """
        return (int(self._slider_q), int(self._slider_v), int(self._hinge_q),
                int(self._hinge_v), int(self._actuator))

    def reset(self, theta: float = -np.pi) -> None:
        """Pendulum hanging at rest, hand at the centre."""
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self._slider_q] = 0.0
        self.data.qpos[self._hinge_q] = self.upright + self.sign * theta
        mujoco.mj_forward(self.model, self.data)

    def hand_position(self) -> float:
        """Hand position x [m]."""
        return float(self.data.qpos[self._slider_q])

    def hand_velocity(self) -> float:
        """Hand velocity x_dot [m/s]."""
        return float(self.data.qvel[self._slider_v])

    def pendulum_angle(self) -> float:
        """Pendulum angle theta [rad], 0 upright, unwrapped."""
        return self.sign * (float(self.data.qpos[self._hinge_q]) - self.upright)

    def pendulum_velocity(self) -> float:
        """Pendulum angular velocity theta_dot [rad/s]."""
        return self.sign * float(self.data.qvel[self._hinge_v])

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

    def mass_matrix(self) -> np.ndarray:
        """The 2x2 joint-space mass matrix at the current state, (slider, hinge) order."""
        full = np.empty((2, 2))
        mujoco.mj_fullM(self.model, self.data, full)
        order = [int(self._slider_v), int(self._hinge_v)]
        return full[np.ix_(order, order)]

    def slider_force_for(self, accel: float) -> float:
        """Inverse dynamics: the slider force that accelerates the hand at `accel` now.

        With the pendulum passive, M [x_ddot, q_ddot] = [F, 0] + f (f: passive minus bias
        forces, gravity included) gives q_ddot from its row and then F. Needs the state's
        forward dynamics computed (`mj_forward`); constraint forces are left out.
        """
        data = self.data
        (m_xx, m_xq), (m_qx, m_qq) = self.mass_matrix()
        free = data.qfrc_passive - data.qfrc_bias
        f_x, f_q = float(free[self._slider_v]), float(free[self._hinge_v])
        q_ddot = (f_q - m_qx * accel) / m_qq
        return m_xx * accel + m_xq * q_ddot - f_x

    def pendulum_effective_length(self) -> float:
        """I / (m l_c) of the pendulum about the hinge, from the compiled model (Eq. 1's l)."""
        return self._effective_length

    def _upright_mass_matrix(self) -> np.ndarray:
        """The mass matrix with the pendulum upright; the world is left reset (hanging).

        At upright the hinge's diagonal is the pendulum's I about the hinge (armature
        included), its coupling with the slider m l_c and the slider's diagonal the whole
        moving mass.
        """
        self.reset(0.0)
        matrix = self.mass_matrix()
        self.reset()
        return matrix


def frame_timestep(timestep: float) -> float:
    """The physics step used for a model's `timestep`: the longest that divides 1/60 s and is
    not above it (the model's own where it divides the frame, to rounding)."""
    steps = FRAME_DT / timestep
    if abs(steps - round(steps)) <= 1e-6:
        return timestep
    # Never coarser than the model's: its author chose the step for stability and accuracy.
    return FRAME_DT / math.ceil(steps)


def _vector(v: np.ndarray) -> str:
    """A direction for a message, e.g. (0 -1 0)."""
    return "(" + " ".join(f"{c:.3g}" for c in v) + ")"


def model_path(robot: RobotSettings) -> Path:
    """The robot's MJCF file (`robot.path`; the pipeline makes a user's path absolute)."""
    return Path(robot.path)


def build_world(robot: RobotSettings) -> World:
    """Compile the robot's MJCF into a World.

    The MJCF is the user's file (`robot.path`) or the one built from the config.
    """
    hand = robot.hand
    if not robot.path:
        return World(mujoco.MjModel.from_xml_string(robot_mjcf(robot)),
                     workspace=hand.workspace_m, accel_limit=hand.accel_limit_m_s2)
    path = model_path(robot)
    try:
        path.read_bytes()
    except OSError as error:
        raise InputError(f"{path}: cannot read the MJCF model ({error.strerror})") from None
    try:
        model = mujoco.MjModel.from_xml_path(str(path))
    except ValueError as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else "unreadable"
        raise InputError(f"{path}: not a MuJoCo MJCF model ({first})") from None
    return World(model, str(path), robot.slider, robot.hinge, robot.actuator,
                 hand.workspace_m, hand.accel_limit_m_s2)


def pendulum_length(robot: RobotSettings, world: World | None = None) -> float:
    """The robot's pendulum length as the project idealises it (§3, Eq. 1's l).

    The Kalman filter's `robot.estimator.length_m`, or the model's I / (m l_c) where that is
    null (from `world`, the robot's own, if given).
    """
    if robot.estimator.length_m is not None:
        return float(robot.estimator.length_m)
    return (world or build_world(robot)).pendulum_effective_length()
