"""Step `demonstrate`: the job's demonstration files, the user's or the synthetic demonstrator's."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from pipeline import io, settings
from pipeline.config import Config
from pipeline.motion_cache import cached_motion, motion_key
from pipeline.project import user_path
from pipeline.steps.ingest import ingest_balance, ingest_swing_up
from pipeline.steps.layout import DEMO_SEED, rng_for
from pipeline.video_demo import summary_line, tracked_demonstration, write_video_files
from stages.execute.world import build_world
from stages.ingest import open_video, read_recording
from stages.ingest.demonstrator import (
    Recording,
    balancing_motion,
    draw_wavering,
    record,
    swing_up_motion,
)


def check_user_files(config: Config) -> None:
    """Check the user's files the config names, before any job starts: the format of the
    recordings, that a video opens (its tracking is the job's), and that a robot MJCF compiles
    and has the joints and actuator it needs."""
    for source in (config.demo.path, config.demo.balance_path):
        if source:
            read_recording(user_path(source))
    if config.demo.video.path:
        open_video(user_path(config.demo.video.path))
    if config.robot.path:
        build_world(settings.robot(config))


def write_recording(path: Path, recording: Recording) -> None:
    """The documented CSV format: header t,theta,x; s, rad, m."""
    rows = np.column_stack([recording.t, recording.theta, recording.x])
    lines = ["t,theta,x"] + [f"{t:.6f},{th:.6f},{x:.6f}" for t, th, x in rows]
    io.write_text(path, "\n".join(lines) + "\n")


def copy_user_file(config: Config, source: str, target: Path,
                   check: Callable[[Config, Path], object]) -> None:
    """Check a user's recording with ingestion's own checks, then copy it into the job.

    Checked where the user put it, so every error names the user's file, not the job's copy.
    """
    path = user_path(source)
    check(config, path)
    io.write_bytes(target, path.read_bytes())


def designed_swing_up(config: Config) -> Recording:
    """The synthetic demonstrator's swing-up without noise, from the cache when it has it."""
    human = config.demo.demonstrator
    args = (human.pumps, human.length_m, human.hand_range_m, settings.capture(config),
            human.balance_after_s, human.pump_accel_m_s2)
    return cached_motion(motion_key("swing_up", args=args), lambda: swing_up_motion(*args))


def demonstrate(config: Config, job: Path) -> tuple[Path, Path]:
    """The demonstration files in `job/demo/`: the user's, or the synthetic demonstrator's.

    The first step of a job, so it checks all the user's files before anything is written.
    """
    check_user_files(config)
    d, human = config.demo, config.demo.demonstrator
    swing_path = Path(job) / "demo" / "demonstration.csv"
    balance_path = Path(job) / "demo" / "balancing.csv"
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
        write_recording(swing_path, record(designed_swing_up(config), human.angle_noise_rad,
                                           human.position_noise_m,
                                           rng_for(config, DEMO_SEED, 0)))
    if not d.balance_path:
        rng = rng_for(config, DEMO_SEED, 1)
        wavering = draw_wavering(human.balance_data_s, human.balance_push_rad_s, rng)
        args = (settings.balancing_length(config), human.balance_data_s,
                human.balance_hand_noise_m_s2)
        key = motion_key("balancing", args=args, freq=wavering.freq, phase=wavering.phase,
                         pushes=wavering.pushes)
        motion = cached_motion(key, lambda: balancing_motion(*args, wavering))
        write_recording(balance_path, record(motion, human.angle_noise_rad,
                                             human.position_noise_m, rng))
    return swing_path, balance_path
