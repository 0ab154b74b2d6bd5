"""The hand's servos: tracking an acceleration reference, one control per physics step."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable

import mujoco

from stages.execute.world import World
from stages.robot import RobotSettings


class HandServo(ABC):
    """Tracks an acceleration reference, integrated over each frame, one control per physics step.

    The built robot's servo (`MassServo`) ignores the pendulum's load and its actuator adds a
    first-order lag: the hand does not follow commands exactly, the way a real arm does not.
    """

    def __init__(self, world: World, robot: RobotSettings) -> None:
        """Reference starts at the hand's current position, at rest."""
        self.world = world
        self.kp, self.kv = robot.servo.kp, robot.servo.kv
        self.position, self.velocity = world.hand_position(), 0.0
        self.control = self.controller()

    @abstractmethod
    def controller(self) -> Callable[[float, float, float], float]:
        """The actuator's control law: (accel, position, velocity) of the reference -> control.

        A function rather than a method: it runs every physics step, where a closure over
        its constants and MuJoCo's arrays costs half what a method's attribute lookups do.
        """

    def frame(self, accel: float, seen_after: int,
              kicks: dict[int, float] | None = None) -> tuple[float, float, float]:
        """Track a constant commanded acceleration over one 60 Hz frame of physics steps.

        Returns the true (theta, x) after physics step `seen_after` (1 to substeps) of the
        frame, what the camera sees then (see `vision_timing`), and the hand's velocity then,
        what its encoders report at the camera's exposure. `kicks` maps a physics step
        of the frame (1 to substeps) to a jump of the hinge's velocity (qvel) just before it.
        """
        world = self.world
        model, data = world.model, world.data
        qpos, qvel, ctrl = data.qpos, data.qvel, data.ctrl
        slider_q, slider_v, hinge_q, hinge_v, actuator = world.addresses()
        sign, upright = world.sign, world.upright
        # The loop keeps the reference and MuJoCo's arrays in locals: it runs every physics step.
        h, limit, step, control = world.timestep, world.workspace, mujoco.mj_step, self.control
        half_h2, h_accel = 0.5 * h * h * accel, h * accel
        position, velocity = self.position, self.velocity
        for substep in range(1, world.substeps + 1):
            if kicks and substep in kicks:
                qvel[hinge_v] += kicks[substep]  # an impulse: the state mj_step integrates
            ctrl[actuator] = control(accel, position, velocity)
            step(model, data)
            position += h * velocity + half_h2
            velocity += h_accel
            if abs(position) > limit:
                # The controller's own software limit: the reference never leaves the workspace.
                position, velocity = min(max(position, -limit), limit), 0.0
            if substep == seen_after:
                seen = (sign * (float(qpos[hinge_q]) - upright), float(qpos[slider_q]),
                        float(qvel[slider_v]))
        self.position, self.velocity = position, velocity
        return seen


class MassServo(HandServo):
    """The built robot's servo: PD plus feed-forward of the hand's own mass (not the load)."""

    def __init__(self, world: World, robot: RobotSettings) -> None:
        """Gains and the hand's mass (as the feed-forward assumes it) from the robot config."""
        assumed = robot.servo.feedforward_mass_kg
        # Set before the control law is made (HandServo).
        self.mass = robot.hand.mass_kg if assumed is None else assumed
        super().__init__(world, robot)

    def controller(self) -> Callable[[float, float, float], float]:
        """The force: the hand's mass times accel plus PD on the reference."""
        mass, kp, kv = self.mass, self.kp, self.kv
        qpos, qvel = self.world.data.qpos, self.world.data.qvel
        slider_q, slider_v = self.world.addresses()[:2]

        def control(accel: float, position: float, velocity: float) -> float:
            """The slider force for the reference (accel, position, velocity)."""
            return (mass * accel + kp * (position - float(qpos[slider_q]))
                    + kv * (velocity - float(qvel[slider_v])))

        return control


class ModelServo(HandServo):
    """A user's model: inverse dynamics on its own mass matrix, then its actuator's control.

    The slider force that gives the commanded acceleration with the pendulum's load (the
    model's mass matrix and bias forces, `World.slider_force_for`), plus PD on the reference
    (robot.servo.kp, kv) unless the actuator is a position servo, which corrects position
    errors itself around the reference; then the control giving that force (`Drive.control`).
    """

    def __init__(self, world: World, robot: RobotSettings) -> None:
        """Gains from the robot config; the actuator's force law from the model."""
        super().__init__(world, robot)
        if world.drive.servo:
            self.kp = self.kv = 0.0  # read by the control law at every call

    def controller(self) -> Callable[[float, float, float], float]:
        """The control for the reference, from the model at the current state."""
        return self._control

    def _control(self, accel: float, position: float, velocity: float) -> float:
        """Inverse dynamics at the current state, PD on the reference, the actuator's control."""
        world = self.world
        mujoco.mj_forward(world.model, world.data)
        x, x_dot = world.hand_position(), world.hand_velocity()
        force = (world.slider_force_for(accel) + self.kp * (position - x)
                 + self.kv * (velocity - x_dot))
        return world.drive.control(force, x, x_dot, position, velocity)
