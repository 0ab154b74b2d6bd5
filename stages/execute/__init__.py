"""Stage `execute`: run one trial on the simulated robot (§3, §5).

The hand follows commanded accelerations open loop (the demonstrated hand motion for
imitation, the plan afterwards) through an imperfect servo; vision sees (theta, x) at 60 Hz
with noise and delay; a Kalman filter predicts the present state; when the *estimated* state
enters the capture region the LQR balance policy (Eq. 5) takes over. Every command (open loop,
balance or parking) passes the hand's safety envelope: within its acceleration limit, and never
more than it can still brake to a stop inside its workspace (`braking_envelope`).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from stages.execute.estimator import CommandHistory, DelayedVisionEstimator
from stages.execute.robot import RobotSettings
from stages.execute.world import World, build_world, pendulum_length
from stages.task import in_capture_region
from stages.vocabulary import FRAME_DT, BalancePolicy, TrialRecord

# After the open-loop motion, if the balance controller has not taken over, the hand is
# brought to rest at the centre by a critically damped reference (rad/s).
PARK_BANDWIDTH = 4.0


@dataclass(frozen=True)
class ExecutionSettings:
    """How a trial runs: capture region (§5), length of the balancing phase."""

    capture_angle: float
    capture_velocity: float
    balance_s: float


def braking_envelope(position: float, velocity: float, limit: float, accel_limit: float,
                     h: float = FRAME_DT) -> tuple[float, float]:
    """The accelerations for the next frame after which the hand can still stop within ±limit.

    A constant acceleration u over a frame, then braking at `accel_limit`, takes the hand
    reference furthest out either at its stopping point p1 + v1^2 / (2 accel_limit) (still moving
    out at the frame's end, velocity v1) or at the frame's own turning point; both grow with u.
    The bounds keep that furthest point within ±limit and u within ±accel_limit. A reference
    that can stop keeps a non-empty range (braking at the limit leaves the stopping point
    where it was), so whatever is commanded, the hand is never sent beyond its workspace.
    """
    a = accel_limit

    def highest(p: float, v: float) -> float:
        # Largest u keeping the furthest point of the motion towards +limit at or below it.
        coast = p + 0.5 * h * v - limit  # where the frame ends if it ends at rest, minus limit
        if coast <= 0.0:  # still moving out after the frame: its stopping point is the bound
            v1 = 0.5 * (math.sqrt((a * h) ** 2 - 8.0 * a * coast) - a * h)
            return (v1 - v) / h
        # It must turn within this frame (v > 0): its turning point p + v^2 / (2 |u|) bounds it.
        return -v * v / (2.0 * max(limit - p, 1e-12))

    # Plain floats (math, min/max): this runs every frame, and numpy's scalar calls cost more
    # than the arithmetic.
    upper = highest(position, velocity)
    lower = -highest(-position, -velocity)
    return float(min(max(lower, -a), a)), float(min(max(upper, -a), a))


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

    def frame(self, accel: float, seen_after: int) -> tuple[float, float]:
        """Track a constant commanded acceleration over one 60 Hz frame of physics steps.

        Returns the true (theta, x) after physics step `seen_after` (1 to substeps) of the
        frame: what the camera sees then (see `vision_timing`).
        """
        world = self.world
        model, data = world.model, world.data
        qpos, ctrl = data.qpos, data.ctrl
        slider_q, _, hinge_q, _, actuator = world.addresses()
        sign, upright = world.sign, world.upright
        # The loop keeps the reference and MuJoCo's arrays in locals: it runs every physics step.
        h, limit, step, control = world.timestep, world.workspace, mujoco.mj_step, self.control
        half_h2, h_accel = 0.5 * h * h * accel, h * accel
        position, velocity = self.position, self.velocity
        for substep in range(1, world.substeps + 1):
            ctrl[actuator] = control(accel, position, velocity)
            step(model, data)
            position += h * velocity + half_h2
            velocity += h_accel
            if abs(position) > limit:
                # The controller's own software limit: the reference never leaves the workspace.
                position, velocity = min(max(position, -limit), limit), 0.0
            if substep == seen_after:
                seen = (sign * (float(qpos[hinge_q]) - upright), float(qpos[slider_q]))
        self.position, self.velocity = position, velocity
        return seen


def vision_timing(delay_steps: int, substeps: int) -> tuple[int, int]:
    """When the camera's image of frame k was taken: (frames before k, physics step in it).

    Vision at frame k sees the state `delay_steps` physics steps before it, after step
    substeps * k - delay_steps: step `seen_after` (1 to substeps) of frame k - `frames_back`
    (before the trial, the robot at rest where it starts). Only that step of each frame is
    recorded.
    """
    seen_after = -delay_steps % substeps or substeps
    return (delay_steps + seen_after) // substeps, seen_after


class MassServo(HandServo):
    """The built robot's servo: PD plus feed-forward of the hand's own mass (not the load)."""

    def __init__(self, world: World, robot: RobotSettings) -> None:
        """Gains and the hand's mass from the robot config."""
        self.mass = robot.hand.mass_kg  # before the control law is made (HandServo)
        super().__init__(world, robot)

    def controller(self) -> Callable[[float, float, float], float]:
        """The force: the hand's mass times accel plus PD on the reference."""
        mass, kp, kv = self.mass, self.kp, self.kv
        qpos, qvel = self.world.data.qpos, self.world.data.qvel
        slider_q, slider_v = self.world.addresses()[:2]

        def control(accel: float, position: float, velocity: float) -> float:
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


def execute(
    robot: RobotSettings,
    open_loop_accel: np.ndarray,
    balance: BalancePolicy | None,
    settings: ExecutionSettings,
    rng: np.random.Generator,
    world: World | None = None,
) -> TrialRecord:
    """Stage `execute`: one trial from the hanging pendulum; returns everything recorded."""
    world = world or build_world(robot)
    world.reset()
    vision, estimator_cfg = robot.vision, robot.estimator
    accel_limit = world.accel_limit
    open_loop = np.clip(np.asarray(open_loop_accel, dtype=float), -accel_limit, accel_limit)
    n_open = open_loop.size
    n_frames = n_open + int(round(settings.balance_s / FRAME_DT))
    delay_steps = int(round(vision.delay_s / world.timestep))
    commands = CommandHistory(n_frames)
    # What the filter's model is driven by: the hand's own accelerations as its joint sensors
    # report them (undelayed), or the commands (robot.estimator.hand_from).
    hand_motion = CommandHistory(n_frames) if estimator_cfg.hand_from == "encoders" else commands
    start = world.state()
    estimator = DelayedVisionEstimator(
        start, pendulum_length(robot, world), delay_steps * world.timestep, vision.angle_noise_rad,
        vision.position_noise_m, estimator_cfg.angular_accel_noise, estimator_cfg.accel_noise,
        hand_motion, predict_forward=vision.predict_forward,
    )
    servo = (ModelServo if robot.path else MassServo)(world, robot)
    # The true (theta, x) each frame's camera image shows (`vision_timing`); before the trial
    # the robot was at rest where it starts.
    frames_back, seen_after = vision_timing(delay_steps, world.substeps)
    seen_by_frame = [tuple(start[[0, 2]])] * frames_back

    t = np.arange(n_frames + 1) * FRAME_DT
    estimated = np.empty((n_frames + 1, 4))
    hand_accel = np.zeros(n_frames)
    mode = np.zeros(n_frames, dtype=np.int8)
    switch = -1
    limit = world.workspace - 1e-3

    # All frames' vision noise in one draw: the same numbers, in the same order, as one draw
    # per frame.
    noise = rng.normal(0.0, [vision.angle_noise_rad, vision.position_noise_m],
                       (n_frames + 1, 2)).tolist()
    delay = delay_steps * world.timestep
    qpos, qvel = world.data.qpos, world.data.qvel
    slider_q, slider_v, hinge_q, hinge_v, _ = world.addresses()
    sign, upright = world.sign, world.upright
    # A necessary condition of the capture region, in plain floats, so that the full check
    # (numpy, several microseconds) runs only near upright: |wrap(theta)| < angle needs
    # cos(theta) > cos(angle) (with a margin for rounding at the boundary).
    near_upright = math.cos(settings.capture_angle) - 1e-9
    lqr_gain = -balance.gain[:4] if balance is not None else None  # Eq. 5's u = -K x
    # A frame's bookkeeping in plain floats and lists, made arrays after the trial (the same
    # numbers as world.state()): numpy's per-element calls cost more than the arithmetic.
    true_states, measured, at_limit, times = [], [], [], t.tolist()
    for k in range(n_frames + 1):
        x = float(qpos[slider_q])
        true_states.append((sign * (float(qpos[hinge_q]) - upright), sign * float(qvel[hinge_v]),
                            x, float(qvel[slider_v])))
        at_limit.append(abs(x) >= limit)
        (angle, position), (angle_noise, position_noise) = seen_by_frame[k], noise[k]
        seen = (angle + angle_noise, position + position_noise)
        measured.append(seen)
        estimator.update(times[k] - delay, seen)
        estimated[k] = estimator.estimate(times[k])
        if k == n_frames:
            break
        if (switch < 0 and balance is not None and math.cos(estimated[k, 0]) > near_upright
                and in_capture_region(estimated[k], settings.capture_angle,
                                      settings.capture_velocity)):
            switch = k
        if switch >= 0:
            state = estimated[k].copy()
            # wrap_angle in plain floats (the same arithmetic as numpy's remainder).
            state[0] = (float(state[0]) + math.pi) % (2 * math.pi) - math.pi
            u = float(lqr_gain @ state)
            if balance.gain.size == 7:  # designed for the servo: its recent accelerations
                past = (hand_accel[k - 1] if k else 0.0, hand_accel[k - 2] if k > 1 else 0.0,
                        commands.values[k - 1] if k else 0.0)
                u -= float(balance.gain[4:] @ np.array(past))
            mode[k] = 1
        elif k < n_open:
            u = open_loop[k]
        else:
            u = -PARK_BANDWIDTH**2 * servo.position - 2 * PARK_BANDWIDTH * servo.velocity
        lowest, highest = braking_envelope(servo.position, servo.velocity, world.workspace,
                                           accel_limit)
        u = min(max(float(u), lowest), highest)
        commands.set(k, u)
        velocity_before = world.hand_velocity()
        seen_by_frame.append(servo.frame(u, seen_after))
        hand_accel[k] = accel = (world.hand_velocity() - velocity_before) / FRAME_DT
        if hand_motion is not commands:
            hand_motion.set(k, accel)
    return TrialRecord(
        t=t, true_states=np.array(true_states), measured_t=t - delay,
        measured=np.array(measured), estimated=estimated,
        commanded=commands.values[:n_frames].copy(), hand_accel=hand_accel, mode=mode,
        at_limit=np.array(at_limit), switch_frame=switch, open_loop_frames=n_open,
    )
