"""The demonstration's video in the job's Rerun recording, its tracked markers overlaid.

Under `demonstration/` on the `sim_time` timeline (the demonstration's own: the video's time
from its trim, times the Froude time scale if rescaled): the video (an MP4 as an `AssetVideo`
with a frame reference per frame, other containers and codecs Rerun does not decode, such as
the MPEG-4 part 2 OpenCV writes, as downsampled images), the hand and tip
markers as tracked (`Points2D` in the video's pixels, in the markers' colours; grey where
interpolated), and the demonstration's θ and x. Only the job's recording holds it: a copy per
trial file would repeat the video in each.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from pipeline import io
from pipeline.steps import layout
from stages.ingest.video import video_frames

ROOT = "demonstration"
MP4_SUFFIXES = {".mp4", ".m4v"}  # what Rerun's AssetVideo reads (in the codecs it decodes)
IMAGE_FPS = 10.0  # other containers: at most this many frames a second ...
IMAGE_WIDTH = 320  # ... at most this wide, JPEG-compressed, to keep the recording small
LOST_COLOR = (150, 150, 150)  # a marker interpolated over frames where it was lost


def video_of(job: Path) -> tuple[dict, dict[str, np.ndarray]] | None:
    """A job's video record and marker tracks, None if its demonstration is no video's."""
    record = Path(job) / layout.VIDEO_JSON
    if not record.exists():
        return None
    return io.read_json(record), io.read_npz(Path(job) / layout.VIDEO_TRACKS)


def mp4_asset(path: Path) -> tuple[rr.AssetVideo, np.ndarray] | None:
    """The video as Rerun's AssetVideo with its frames' timestamps [ns]; None for another
    container or a codec Rerun does not decode."""
    if path.suffix.lower() not in MP4_SUFFIXES:
        return None
    asset = rr.AssetVideo(path=path)
    try:
        return asset, asset.read_frame_timestamps_nanos()
    except RuntimeError:  # 'Video track uses unsupported codec "mp4v"'
        return None


def log_video(rec, record: dict, tracks: dict[str, np.ndarray], timeline: str) -> None:
    """The video, its marker overlay and a note of what tracking found, under `demonstration/`."""
    path, scale = Path(record["path"]), float(record.get("time_scale", 1.0))
    rec.log(f"{ROOT}/note", rr.TextDocument(
        f"{path}: {record['frames']} frames at {record['fps']:g} fps from "
        f"{record['start_s']:g} s; hand lost in {record['hand_lost']}, tip in "
        f"{record['tip_lost']} frames (interpolated); {1000 * record['metres_per_px']:.3f} mm/px"
        + ("" if path.is_file() else "; the video is no longer there")), static=True)
    t = np.asarray(tracks["t"], float)
    found = mp4_asset(path) if path.is_file() else None
    if found is not None:
        asset, stamps = found
        rec.log(f"{ROOT}/video", asset, static=True)
        start, end = record["start_s"] * 1e9, (record["start_s"] + t[-1]) * 1e9 + 1e6
        stamps = stamps[(stamps >= start - 1e6) & (stamps <= end)]
        rec.send_columns(f"{ROOT}/video", indexes=[rr.TimeColumn(
            timeline, duration=(stamps / 1e9 - record["start_s"]) * scale)],
            columns=rr.VideoFrameReference.columns_nanos(stamps))
    elif path.is_file():
        fps = float(record["fps"])
        every = max(1, int(round(fps / IMAGE_FPS)))
        _, width, _, frames = video_frames(path, record["start_s"], record["start_s"] + t[-1])
        shrink = min(1.0, IMAGE_WIDTH / width)
        for k, frame in enumerate(frames):
            if k % every:
                continue
            small = cv2.resize(frame, None, fx=shrink, fy=shrink, interpolation=cv2.INTER_AREA)
            rec.set_time(timeline, duration=k / fps * scale)
            # the overlay is in the video's pixels: the image is stretched back to them
            # decoded frames are BGR, Rerun's RGB
            rec.log(f"{ROOT}/video", rr.Image(cv2.cvtColor(small, cv2.COLOR_BGR2RGB)).compress())
        rec.log(f"{ROOT}/video", rr.Transform3D(scale=1.0 / shrink), static=True)
    lost = np.column_stack([tracks["hand_lost"], tracks["tip_lost"]])
    own = np.array([record["hand_rgb"], record["tip_rgb"]])
    colors = np.where(lost[..., None], LOST_COLOR, own).reshape(-1, 3)
    positions = np.stack([tracks["hand"], tracks["tip"]], axis=1).reshape(-1, 2)
    rec.log(f"{ROOT}/markers", rr.Points2D.from_fields(radii=[6.0]), static=True)
    rec.send_columns(f"{ROOT}/markers",
                     indexes=[rr.TimeColumn(timeline, duration=t * scale)],
                     columns=rr.Points2D.columns(positions=positions,
                                                 colors=colors.astype(np.uint8)).partition(
                         lengths=[2] * t.size))
    rec.log(f"{ROOT}/pendulum", rr.LineStrips2D.from_fields(colors=[(30, 30, 30)]), static=True)
    rec.send_columns(f"{ROOT}/pendulum", indexes=[rr.TimeColumn(timeline, duration=t * scale)],
                     columns=rr.LineStrips2D.columns(
                         strips=np.stack([tracks["hand"], tracks["tip"]], axis=1)))


def video_view():
    """The blueprint tab of the demonstration's video beside its θ and x."""
    return rrb.Horizontal(
        rrb.Spatial2DView(origin=ROOT, name="demonstration (video)"),
        rrb.Vertical(rrb.TimeSeriesView(origin=f"{ROOT}/theta", name="theta (rad)"),
                     rrb.TimeSeriesView(origin=f"{ROOT}/x", name="hand x (m)")),
        column_shares=[3, 2], name="demonstration (video)",
    )
