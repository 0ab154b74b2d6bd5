"""A demonstration from the user's video (`demo.video.path`): tracked, checked, written to the job.

The job gets the tracked swing-up as `demo/demonstration.csv` (the CSV format, so everything
after ingestion is as for a recorded one), and for the Rerun recording `demo/video.json` (the
video's absolute path, frame rate, size, trim and scale) and `demo/video_tracks.npz` (the
markers' pixels per frame). The video itself is not copied: a phone video in every job folder
costs more than the recording's one copy, and the job's record names the file it came from.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.config import Config
from pipeline.project import user_path
from pipeline.settings.ingest import demo_length_ratio
from pipeline.settings.video import video as video_settings
from pipeline.steps import layout
from stages.ingest.demonstration import demonstration_of
from stages.ingest.video import TrackedVideo, track_video


def tracked_demonstration(config: Config) -> tuple[Path, TrackedVideo]:
    """The user's video tracked and its swing-up checked as ingestion checks a CSV's, every
    refusal naming the video file."""
    path = user_path(config.demo.video.path)
    tracked = track_video(path, video_settings(config))
    demonstration_of(str(path), tracked.t, tracked.theta, tracked.x, config.capture.angle_rad,
                     config.capture.velocity_rad_s, config.smoothing.swing,
                     demo_length_ratio(config))
    return path, tracked


def summary_line(path: Path, tracked: TrackedVideo) -> str:
    """The log's line on a tracked video: frames, rate, lost frames, scale."""
    tr = tracked.tracks
    return (f"demonstrate: {path}: {tr.t.size} frames at {tr.fps:g} fps ({tr.width}x{tr.height})"
            f" from {tr.start_s:g} s; hand marker lost in {int(tr.hand_lost.sum())}, tip in "
            f"{int(tr.tip_lost.sum())} frames (interpolated); scale "
            f"{1000 * tracked.metres_per_px:.3f} mm/px; {tracked.t.size} samples at 60 Hz")


def write_video_files(config: Config, job: Path, path: Path, tracked: TrackedVideo) -> None:
    """The video's record and marker tracks in the job folder (module docstring); `time_scale`
    is the ingested demonstration's time per video second (Froude rescaling's)."""
    tr, video = tracked.tracks, video_settings(config)
    io.write_json(Path(job) / layout.VIDEO_JSON, {
        "time_scale": float(np.sqrt(demo_length_ratio(config))),
        "hand_rgb": list(video.hand.rgb), "tip_rgb": list(video.tip.rgb),
        "path": str(path.resolve()), "fps": tr.fps, "width": tr.width, "height": tr.height,
        "start_s": tr.start_s, "frames": int(tr.t.size), "metres_per_px": tracked.metres_per_px,
        "hand_lost": int(tr.hand_lost.sum()), "tip_lost": int(tr.tip_lost.sum())})
    io.write_npz(Path(job) / layout.VIDEO_TRACKS, t=tr.t, hand=tr.hand, tip=tr.tip,
                 hand_lost=tr.hand_lost, tip_lost=tr.tip_lost)

