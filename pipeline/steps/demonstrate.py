"""Step `demonstrate`: the job's demonstration files, the user's or the synthetic demonstrator's."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from pipeline import atomic
from pipeline.config import AUTO_PUMPS, PUMPS, Config
from pipeline.motion_cache import cached_motion, motion_key
from pipeline.project import user_path
from pipeline.seeds import DEMO_SEED, rng_for
from pipeline.settings.ingest import balancing_length, demo_length_ratio, hand_limits
from pipeline.settings.robot import robot as robot_settings
from pipeline.settings.task import capture as capture_region
from pipeline.steps import layout
from pipeline.steps.ingest import ingest_balance, ingest_swing_up
from pipeline.video_demo import summary_line, tracked_demonstration, write_video_files
from stages.errors import InputError
from stages.execute.world import World, build_world
from stages.ingest.demonstration import demonstration_of
from stages.ingest.demonstrator import (
    Recording,
    balancing_motion,
    draw_wavering,
    record,
    swing_up_motion,
)
from stages.ingest.feasibility import describe, fits, hand_demand
from stages.ingest.recording import read_recording
from stages.ingest.video import open_video


def check_user_files(config: Config) -> World | None:
    """Check the user's files the config names, before any job starts: the format of the
    recordings, that a video opens (its tracking is the job's), and that a robot MJCF compiles
    and has the joints and actuator it needs; returns the user's robot (None: the built one)."""
    for source in (config.demo.path, config.demo.balance_path):
        if source:
            read_recording(user_path(source))
    if config.demo.video.path:
        open_video(user_path(config.demo.video.path))
    return build_world(robot_settings(config)) if config.robot.path else None


def write_recording(path: Path, recording: Recording) -> None:
    """The documented CSV format: header t,theta,x; s, rad, m."""
    rows = np.column_stack([recording.t, recording.theta, recording.x])
    lines = ["t,theta,x"] + [f"{t:.6f},{th:.6f},{x:.6f}" for t, th, x in rows]
    atomic.write_text(path, "\n".join(lines) + "\n")


def copy_user_file(config: Config, source: str, target: Path,
                   check: Callable[[Config, Path], object]) -> None:
    """Check a user's recording with ingestion's own checks, then copy it into the job.

    Checked where the user put it, so every error names the user's file, not the job's copy.
    """
    path = user_path(source)
    check(config, path)
    atomic.write_bytes(target, path.read_bytes())


def designed_swing_up(config: Config, pumps: int | None = None) -> Recording:
    """The synthetic demonstrator's swing-up without noise with `pumps` pumps (None: the
    config's count, or with pumps=auto the fewest that fit), from the cache when it has it."""
    human = config.demo.demonstrator
    # The key holds the count itself, so that auto shares the entries of 1 and 2.
    args = (pumps or demonstrated_pumps(config)[0], human.length_m, human.hand_range_m,
            capture_region(config), human.balance_after_s, human.pump_accel_m_s2)
    return cached_motion(motion_key("swing_up", args=args), lambda: swing_up_motion(*args))


def demonstrated_pumps(config: Config, world: World | None = None) -> tuple[int, str | None]:
    """The synthetic demonstrator's count of pumps, and with pumps=auto the line saying which
    it took: the fewest whose swing-up, ingested as the job's will be, fits the robot's hand
    (`world`, built if not given); with none fitting, two, the gentler."""
    human = config.demo.demonstrator
    if human.pumps != AUTO_PUMPS:
        return human.pumps, None
    limits = hand_limits(config, world)
    gives = f"the robot's {limits.accel:.1f} m/s² and ±{limits.workspace:g} m"
    counts = [p for p in PUMPS if p != AUTO_PUMPS]
    refused = []
    for pumps in counts:
        try:
            motion = designed_swing_up(config, pumps)
        except InputError:
            if pumps == counts[-1]:
                raise
            refused.append(f"no {pumps}-pump swing-up at this pump_accel_m_s2")
            continue
        demand = hand_demand(demonstration_of(
            f"the designed {pumps}-pump swing-up", motion.t, motion.theta, motion.x,
            *capture_region(config), config.smoothing.swing, demo_length_ratio(config),
        ), config.feasibility.work_share)
        if fits(demand, limits):
            break
        refused.append(f"{pumps} asks {describe(demand)}")
    choice = "the fewest that fit" if fits(demand, limits) else "the gentler, though none fits"
    return pumps, (f"demo.demonstrator.pumps=auto: {pumps}, {choice} {gives}"
                   + "".join(f"; {r}" for r in refused))


def demonstrate(config: Config, job: Path) -> tuple[Path, Path]:
    """The demonstration files in `job/demo/`: the user's, or the synthetic demonstrator's.

    The first step of a job, so it checks all the user's files before anything is written.
    """
    world = check_user_files(config)
    # Printed here, once per job: every step that builds the world would otherwise repeat it.
    if world is not None and world.timestep_note:
        print(world.timestep_note, flush=True)
    d, human = config.demo, config.demo.demonstrator
    swing_path = Path(job) / layout.DEMO_SWING_UP
    balance_path = Path(job) / layout.DEMO_BALANCING
    # Tracked and checked before anything is written: a refused video leaves no job files.
    video = tracked_demonstration(config) if d.video.path else None
    if d.path:
        copy_user_file(config, d.path, swing_path, ingest_swing_up)
    if d.balance_path:
        copy_user_file(config, d.balance_path, balance_path, ingest_balance)
    if video:
        path, tracked = video
        print(summary_line(path, tracked), flush=True)
        write_recording(swing_path, Recording(tracked.t, tracked.theta, tracked.x))
        write_video_files(config, job, path, tracked)
    elif not d.path:
        pumps, note = demonstrated_pumps(config, world)
        if note:
            print(note, flush=True)
        write_recording(swing_path, record(designed_swing_up(config, pumps),
                                           human.angle_noise_rad,
                                           human.position_noise_m,
                                           rng_for(config, DEMO_SEED, 0)))
    if not d.balance_path:
        rng = rng_for(config, DEMO_SEED, 1)
        wavering = draw_wavering(human.balance_data_s, human.balance_push_rad_s, rng)
        args = (balancing_length(config), human.balance_data_s,
                human.balance_hand_noise_m_s2)
        key = motion_key("balancing", args=args, freq=wavering.freq, phase=wavering.phase,
                         pushes=wavering.pushes)
        motion = cached_motion(key, lambda: balancing_motion(*args, wavering))
        write_recording(balance_path, record(motion, human.angle_noise_rad,
                                             human.position_noise_m, rng))
    return swing_path, balance_path
