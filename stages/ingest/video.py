"""A demonstration from a video: two coloured markers tracked, θ and x at 60 Hz (§2's vision).

The camera looks side-on at the plane of motion; one marker sits on the hand (the pivot), one
on the pendulum's tip. Image right is +x and image up is world up, so with the hand at (u_h,
v_h) and the tip at (u_t, v_t) in pixels (rows grow downwards) the pendulum is at
θ = atan2(-(u_t - u_h), -(v_t - v_h)): 0 upright, ±π hanging, positive with the tip left of
the hand (the recording's tip = (x - L sin θ, L cos θ)), unwrapped from the first frame's
hanging −π. The scale is `marker_distance_m` over the markers' median distance in pixels; x is
the hand's column relative to its first frame's. Frame k is at time k / fps from `start_s`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from scipy.interpolate import CubicSpline

from stages.errors import InputError
from stages.ingest.markers import MarkerColor, frame_hsv, marker_centroid
from stages.vocabulary import FRAME_DT

# The slowest frame rate accepted: resampling to 60 Hz interpolates between frames, and below
# this a swing-up's fastest half second is a handful of frames.
MIN_FPS = 20.0
# The shortest video (s, after trimming) that can hold a swing-up.
MIN_VIDEO_S = 0.5


@dataclass(frozen=True)
class VideoSettings:
    """How a video is tracked and when its tracks are refused."""

    hand: MarkerColor
    tip: MarkerColor
    marker_distance_m: float  # between the markers: the image's scale only
    max_lost_fraction: float  # of the frames, per marker, in which it may be missing
    max_distance_variation: float  # of the markers' distance: the 5-95 % range / the median
    start_s: float | None  # trim: the first frame used (None: the file's first)
    end_s: float | None  # trim: the last (None: the file's last)


@dataclass(frozen=True)
class MarkerTracks:
    """The markers' pixel positions per frame; lost frames flagged (NaN as tracked, filled in
    by `track_video`)."""

    t: np.ndarray  # frame times [s] from the first frame used
    hand: np.ndarray  # (frames, 2) column, row [px]
    tip: np.ndarray
    hand_lost: np.ndarray  # (frames,) bool: not found, interpolated
    tip_lost: np.ndarray
    fps: float
    width: int
    height: int
    start_s: float  # the first used frame's time in the file [s]


@dataclass(frozen=True)
class TrackedVideo:
    """A tracked video: its marker tracks, the image scale, and θ and x at 60 Hz."""

    tracks: MarkerTracks
    metres_per_px: float
    t: np.ndarray
    theta: np.ndarray
    x: np.ndarray


def _opened(path: Path) -> tuple[cv2.VideoCapture, float, np.ndarray]:
    """The video opened, its frame rate and first frame (BGR); InputError naming the file if it
    is no video OpenCV decodes or its frame rate is too low."""
    if not path.is_file():
        raise InputError(f"{path}: cannot read (no such file)")
    capture = cv2.VideoCapture(str(path))
    fps = float(capture.get(cv2.CAP_PROP_FPS)) if capture.isOpened() else 0.0
    ok, first = capture.read() if capture.isOpened() else (False, None)
    if not ok:
        capture.release()
        raise InputError(f"{path}: cannot read as a video, expected an MP4, AVI or MOV file "
                         "that FFmpeg decodes")
    if not fps >= MIN_FPS:
        capture.release()
        raise InputError(f"{path}: frame rate {fps:g} fps, expected at least {MIN_FPS:g} fps")
    return capture, fps, first


def open_video(path: Path | str) -> tuple[float, int, int]:
    """Check that a video opens: its frame rate, width and height (InputError naming it)."""
    capture, fps, first = _opened(Path(path))
    capture.release()
    return fps, first.shape[1], first.shape[0]


def video_frames(path: Path, start_s: float | None,
                 end_s: float | None) -> tuple[float, int, int, Iterator[np.ndarray]]:
    """The video's frame rate, width, height and its frames (BGR) from start_s to end_s."""
    capture, fps, first = _opened(Path(path))
    height, width = first.shape[:2]

    def frames() -> Iterator[np.ndarray]:
        """Decoded frames inside the trim, released at the end."""
        frame, k = first, 0
        try:
            while frame is not None:
                t = k / fps
                if end_s is not None and t > end_s + 0.5 / fps:
                    return
                if start_s is None or t >= start_s - 0.5 / fps:
                    yield frame
                ok, frame = capture.read()
                frame, k = (frame if ok else None), k + 1
        finally:
            capture.release()

    return fps, width, height, frames()


def track_markers(path: Path | str, settings: VideoSettings) -> MarkerTracks:
    """Both markers' centroids in every frame (NaN where lost); InputError naming the file if
    a marker is never found or missing in too many frames."""
    path = Path(path)
    fps, width, height, frames = video_frames(path, settings.start_s, settings.end_s)
    found: dict[str, list] = {"hand": [], "tip": []}
    for frame in frames:
        hsv = frame_hsv(frame)
        for name, color in (("hand", settings.hand), ("tip", settings.tip)):
            centroid = marker_centroid(hsv, color)
            found[name].append((np.nan, np.nan) if centroid is None else centroid)
    n = len(found["hand"])
    if n < MIN_VIDEO_S * fps:
        raise InputError(f"{path}: {n} frames in the trimmed video, expected at least "
                         f"{MIN_VIDEO_S:g} s ({int(np.ceil(MIN_VIDEO_S * fps))} frames)")
    t = np.arange(n) / fps
    tracks, lost = {}, {}
    for name, color in (("hand", settings.hand), ("tip", settings.tip)):
        tracks[name] = np.array(found[name], dtype=float)
        lost[name] = np.isnan(tracks[name][:, 0])
        share = float(lost[name].mean())
        if share == 1.0:
            raise InputError(f"{path}: no {name} marker of colour {color.hex} found (no blob of "
                             f"{color.min_area_px} px within {color.hue_tolerance_deg:g}° of its "
                             "hue), expected one in every frame")
        if share > settings.max_lost_fraction:
            raise InputError(f"{path}: {name} marker ({color.hex}) lost in {share:.0%} of the "
                             f"frames, expected at most {settings.max_lost_fraction:.0%}")
    start = 0.0 if settings.start_s is None else round(settings.start_s * fps) / fps
    return MarkerTracks(t=t, hand=tracks["hand"], tip=tracks["tip"], hand_lost=lost["hand"],
                        tip_lost=lost["tip"], fps=fps, width=width, height=height,
                        start_s=start)


def pendulum_angle(hand: np.ndarray, tip: np.ndarray) -> np.ndarray:
    """θ per frame from the markers' pixels (module docstring), unwrapped from hanging at −π."""
    du, dv = tip[:, 0] - hand[:, 0], tip[:, 1] - hand[:, 1]
    theta = np.unwrap(np.arctan2(-du, -dv))
    # the turn is fixed by the first frame: hanging there is −π, not +π
    return theta - 2 * np.pi * np.round((theta[0] + np.pi) / (2 * np.pi))


def filled(t: np.ndarray, values: np.ndarray, seen: np.ndarray) -> np.ndarray:
    """`values` (per frame, any trailing shape) with the unseen frames interpolated by a cubic
    spline through the seen ones, and held at the nearest seen value before and after them."""
    inside = np.clip(t, t[seen][0], t[seen][-1])
    if seen.sum() < 2:
        return np.broadcast_to(values[seen][0], values.shape).copy()
    return CubicSpline(t[seen], values[seen])(inside)
def image_scale(path: Path, tracks: MarkerTracks, settings: VideoSettings) -> float:
    """Metres per pixel from the markers' distance; InputError naming the file if that distance
    varies too much to be one rigid pendulum seen side-on."""
    both = ~(tracks.hand_lost | tracks.tip_lost)
    distance = np.hypot(*(tracks.tip[both] - tracks.hand[both]).T)
    median = float(np.median(distance))
    if median <= 0:
        raise InputError(f"{path}: hand and tip markers coincide, expected two markers apart")
    low, high = np.percentile(distance, [5, 95])
    variation = (high - low) / median
    if variation > settings.max_distance_variation:
        raise InputError(f"{path}: the markers' distance varies by {variation:.0%} "
                         f"({low:.0f}-{high:.0f} px), expected at most "
                         f"{settings.max_distance_variation:.0%}: one rigid pendulum, filmed "
                         "side-on")
    return settings.marker_distance_m / median


def at_60_hz(t: np.ndarray, *series: np.ndarray) -> tuple[np.ndarray, ...]:
    """The series resampled to the pipeline's 60 Hz frames over the same span (cubic spline)."""
    frames = np.arange(int(np.floor(t[-1] / FRAME_DT + 1e-9)) + 1) * FRAME_DT
    return (frames, *(CubicSpline(t, s)(frames) for s in series))


def track_video(path: Path | str, settings: VideoSettings) -> TrackedVideo:
    """Stage `ingest` of a video: the markers tracked, θ and x at 60 Hz (module docstring).

    A lost marker is interpolated in what moves smoothly: the hand in pixels, the tip through θ
    (a straight line between two tip positions would cut the arc), its pixels then put back on
    the pendulum at the markers' median distance.
    """
    path = Path(path)
    raw = track_markers(path, settings)
    scale = image_scale(path, raw, settings)
    both = ~(raw.hand_lost | raw.tip_lost)
    hand = filled(raw.t, raw.hand, ~raw.hand_lost)
    theta = np.full(raw.t.size, np.nan)
    theta[both] = pendulum_angle(raw.hand[both], raw.tip[both])
    theta = filled(raw.t, theta, both)
    pixels = settings.marker_distance_m / scale
    tip = np.where(both[:, None], raw.tip,
                   hand + pixels * np.column_stack([-np.sin(theta), -np.cos(theta)]))
    tracks = dataclasses.replace(raw, hand=hand, tip=tip)
    x = (hand[:, 0] - hand[0, 0]) * scale
    t, theta, x = at_60_hz(raw.t, theta, x)
    return TrackedVideo(tracks=tracks, metres_per_px=scale, t=t, theta=theta, x=x)
