"""Stage `execute`: one trial from the hanging pendulum, open loop then balancing (§3, §5)."""

from __future__ import annotations

import math

import numpy as np

from stages.execute.balance_law import balance_command, balance_gain_at, park_command
from stages.execute.envelope import braking_envelope
from stages.execute.estimator import DelayedVisionEstimator
from stages.execute.pendulum_model import CommandHistory
from stages.execute.servos import MassServo, ModelServo
from stages.execute.settings import ExecutionSettings
from stages.execute.vision import vision_timing
from stages.execute.world import World, build_world, pendulum_length
from stages.robot import DisturbanceSettings, RobotSettings
from stages.task import in_capture_region
from stages.vocabulary import FRAME_DT, BalancePolicy, TrialRecord


def kick_schedule(disturbance: DisturbanceSettings, first_step: int, timestep: float,
                  sign: float) -> dict[int, float]:
    """Physics step (counted from the trial's start) -> the jump of the hinge's qvel before it:
    each kick at the first step at or after its time after the take-over at `first_step`."""
    schedule: dict[int, float] = {}
    for time_s, kick in zip(disturbance.times_s, disturbance.kicks_rad_s, strict=True):
        # The tolerance keeps a time on a step's start (0.5 s at 1/600 s) on that step.
        step = first_step + math.ceil(time_s / timestep - 1e-9)
        schedule[step] = schedule.get(step, 0.0) + sign * kick  # theta_dot = sign * qvel
    return schedule


def frame_kicks(schedule: dict[int, float], frame: int, substeps: int) -> dict[int, float]:
    """The kicks of one frame by its physics step (1 to substeps), as `HandServo.frame` takes."""
    first = frame * substeps
    return {step - first + 1: kick for step, kick in schedule.items()
            if first <= step < first + substeps}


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
    # The true (theta, x) each frame's camera image shows (`vision_timing`); before the trial
    # the robot was at rest where it starts.
    frames_back, seen_after = vision_timing(delay_steps, world.substeps)
    # What the filter's model is driven by: the hand's own accelerations as its joint sensors
    # report them (undelayed), over each frame's pieces before and after the camera's exposure,
    # where the filter's steps start and end; or the commands (robot.estimator.hand_from).
    hand_motion = (CommandHistory(n_frames, seen_after / world.substeps)
                   if estimator_cfg.hand_from == "encoders" else commands)
    start = world.state()
    estimator = DelayedVisionEstimator(
        start, pendulum_length(robot, world), delay_steps * world.timestep, vision.angle_noise_rad,
        vision.position_noise_m, estimator_cfg.angular_accel_noise, estimator_cfg.accel_noise,
        hand_motion, predict_forward=vision.predict_forward,
        damping=estimator_cfg.damping_per_s, friction=estimator_cfg.friction_rad_s2,
    )
    servo = (ModelServo if robot.path else MassServo)(world, robot)
    seen_by_frame = [tuple(start[[0, 2]])] * frames_back

    t = np.arange(n_frames + 1) * FRAME_DT
    estimated = np.empty((n_frames + 1, 4))
    hand_accel = np.zeros(n_frames)
    mode = np.zeros(n_frames, dtype=np.int8)
    switch = -1
    kicks: dict[int, float] = {}  # robot.disturbance, scheduled once the balance controller runs
    limit = world.workspace - 1e-3

    # All frames' vision noise in one draw: the same numbers, in the same order, as one draw
    # per frame.
    noise = rng.normal(0.0, [vision.angle_noise_rad, vision.position_noise_m],
                       (n_frames + 1, 2)).tolist()
    delay = delay_steps * world.timestep
    # A frame's time before and after the camera's exposure (the hand's two accelerations).
    seen_span = seen_after * world.timestep
    unseen_span = FRAME_DT - seen_span if seen_after < world.substeps else 0.0
    qpos, qvel = world.data.qpos, world.data.qvel
    slider_q, slider_v, hinge_q, hinge_v, _ = world.addresses()
    sign, upright = world.sign, world.upright
    # A necessary condition of the capture region, in plain floats, so that the full check
    # (numpy, several microseconds) runs only near upright: |wrap(theta)| < angle needs
    # cos(theta) > cos(angle) (with a margin for rounding at the boundary).
    near_upright = math.cos(settings.capture_angle) - 1e-9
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
            kicks = kick_schedule(robot.disturbance, k * world.substeps, world.timestep, sign)
        if switch >= 0:
            past = (hand_accel[k - 1] if k else 0.0, hand_accel[k - 2] if k > 1 else 0.0,
                    commands.values[k - 1] if k else 0.0)
            u = balance_command(balance_gain_at(balance, k - switch), estimated[k], past)
            mode[k] = 1
        elif k < n_open:
            u = open_loop[k]
        else:
            u = park_command(servo.position, servo.velocity)
        lowest, highest = braking_envelope(servo.position, servo.velocity, world.workspace,
                                           accel_limit)
        u = min(max(float(u), lowest), highest)
        commands.set(k, u)
        velocity_before = world.hand_velocity()
        angle_seen, x_seen, velocity_seen = servo.frame(
            u, seen_after, frame_kicks(kicks, k, world.substeps) if kicks else None)
        seen_by_frame.append((angle_seen, x_seen))
        velocity_after = world.hand_velocity()
        hand_accel[k] = (velocity_after - velocity_before) / FRAME_DT
        if hand_motion is not commands:
            hand_motion.set(k, (velocity_seen - velocity_before) / seen_span,
                            (velocity_after - velocity_seen) / unseen_span if unseen_span else None)
    return TrialRecord(
        t=t, true_states=np.array(true_states), measured_t=t - delay,
        measured=np.array(measured), estimated=estimated,
        commanded=commands.values[:n_frames].copy(), hand_accel=hand_accel, mode=mode,
        at_limit=np.array(at_limit), switch_frame=switch, open_loop_frames=n_open,
    )
