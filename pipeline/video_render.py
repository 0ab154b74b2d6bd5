"""Demonstration videos drawn from a known trajectory: a side-on camera, two coloured markers.

A hand marker (the pivot) and a tip marker on a dark stick, on a plain or cluttered static
background; optionally with motion blur (each frame the mean of sub-frames over a 180° shutter,
centred on the frame's time), image noise and frames in which the tip marker is hidden. World
x is image right, world up image up, as `stages.ingest.video` expects, and the markers have the
colours and distance of `conf/demo/video/default.yaml`. OpenCV draws and encodes them (MPEG-4
part 2 in an MP4, Motion JPEG in an AVI: its wheels encode no H.264).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np
from scipy.interpolate import CubicSpline

from pipeline import atomic
from stages.errors import InputError

HAND_RGB = (44, 160, 44)  # #2ca02c
TIP_RGB = (255, 127, 14)  # #ff7f0e
STICK_RGB = (30, 30, 30)
# Clutter in colours far from both markers' hues: greys, blues, purples, a pale yellow.
CLUTTER_RGB = [(90, 90, 90), (200, 200, 200), (31, 119, 180), (148, 103, 189), (40, 40, 120),
               (230, 230, 150), (20, 20, 20), (120, 160, 220)]
FOURCC = {".mp4": "mp4v", ".m4v": "mp4v", ".mov": "mp4v", ".avi": "MJPG"}  # by the file's suffix


@dataclass(frozen=True)
class Scene:
    """How a demonstration is filmed."""

    fps: float = 30.0
    width: int = 640
    height: int = 480
    px_per_m: float = 500.0
    length_m: float = 0.18  # hand to tip marker
    marker_radius_px: int = 9
    blur: bool = False  # motion blur over a 180° shutter
    noise_std: float = 0.0  # Gaussian image noise, 8-bit levels
    clutter: bool = False  # a static background of shapes in other colours
    hidden_tip: frozenset[int] = field(default_factory=frozenset)  # frames without the tip
    stretch: float = 0.0  # the tip's distance varies by this fraction (no rigid pendulum)
    seed: int = 0


def background(scene: Scene) -> np.ndarray:
    """The static background (RGB): mid grey, with random shapes when cluttered."""
    image = np.full((scene.height, scene.width, 3), 160, np.uint8)
    if not scene.clutter:
        return image
    rng = np.random.default_rng(scene.seed)
    for _ in range(40):
        color = tuple(int(c) for c in CLUTTER_RGB[rng.integers(len(CLUTTER_RGB))])
        u, v = int(rng.integers(scene.width)), int(rng.integers(scene.height))
        size = int(rng.integers(10, 60))
        if rng.random() < 0.5:
            cv2.rectangle(image, (u, v), (u + size, v + size // 2), color, -1)
        else:
            cv2.circle(image, (u, v), size // 2, color, -1)
    return image


def pixels(scene: Scene, theta: float, x: float,
           centre_m: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Hand and tip (column, row) of the pendulum at (θ, x): the hand at mid-height, x =
    `centre_m` in the middle of the image."""
    u0, v0 = scene.width / 2, scene.height / 2
    hand = (u0 + (x - centre_m) * scene.px_per_m, v0)
    length = scene.length_m * (1.0 + scene.stretch * np.sin(3.0 * theta)) * scene.px_per_m
    tip = (hand[0] - length * np.sin(theta), v0 - length * np.cos(theta))
    return hand, tip


def draw(scene: Scene, base: np.ndarray, theta: float, x: float, centre_m: float,
         tip_shown: bool) -> np.ndarray:
    """One sharp frame (RGB) of the pendulum at (θ, x)."""
    image = base.copy()
    hand, tip = pixels(scene, theta, x, centre_m)
    shift = 4  # sub-pixel drawing: OpenCV's coordinates in 1/16 px
    at = [(int(round(u * 16)), int(round(v * 16))) for u, v in (hand, tip)]
    cv2.line(image, at[0], at[1], STICK_RGB, 3, cv2.LINE_AA, shift)
    radius = scene.marker_radius_px * 16
    cv2.circle(image, at[0], radius, HAND_RGB, -1, cv2.LINE_AA, shift)
    if tip_shown:
        cv2.circle(image, at[1], radius, TIP_RGB, -1, cv2.LINE_AA, shift)
    return image


def frames(scene: Scene, t: np.ndarray, theta: np.ndarray,
           x: np.ndarray) -> Iterator[np.ndarray]:
    """The video's frames (RGB, uint8) of the trajectory sampled at `t`, over its whole span."""
    theta_at, x_at = CubicSpline(t, theta), CubicSpline(t, x)
    centre = (float(np.min(x)) + float(np.max(x))) / 2  # the hand's range centred in the image
    base = background(scene)
    rng = np.random.default_rng(scene.seed + 1)
    period = 1.0 / scene.fps
    # sub-frames across the half period the shutter is open, centred on the frame's time
    offsets = np.linspace(-0.25, 0.25, 5) * period if scene.blur else np.zeros(1)
    for k in range(int(np.floor(t[-1] * scene.fps)) + 1):
        times = np.clip(k * period + offsets, t[0], t[-1])
        shown = k not in scene.hidden_tip
        image = np.zeros(base.shape, np.float32)
        for s in times:
            image += draw(scene, base, float(theta_at(s)), float(x_at(s)), centre, shown)
        image /= len(times)
        if scene.noise_std:
            image += rng.standard_normal(image.shape, np.float32) * np.float32(scene.noise_std)
        yield np.clip(np.rint(image), 0, 255).astype(np.uint8)


def write_video(path: Path, scene: Scene, t: np.ndarray, theta: np.ndarray,
                x: np.ndarray) -> Path:
    """Encode the trajectory's video at `path` with OpenCV (the codec from its suffix, FOURCC);
    it appears complete or not at all."""
    path = Path(path)
    fourcc = FOURCC.get(path.suffix.lower())
    if fourcc is None:
        raise InputError(f"{path}: cannot write a video of this type, expected a file name "
                         f"ending in {', '.join(FOURCC)}")
    # the staged file keeps the suffix: OpenCV picks the container from it
    with atomic.atomic_output(path) as partial:
        staged = partial.with_name(partial.name + path.suffix)
        try:
            writer = cv2.VideoWriter(str(staged), cv2.VideoWriter_fourcc(*fourcc), scene.fps,
                                     (scene.width, scene.height))
            if not writer.isOpened():
                raise InputError(f"{path}: OpenCV cannot write a {fourcc} video here")
            for image in frames(scene, t, theta, x):
                writer.write(cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
            writer.release()
            staged.replace(partial)
        finally:
            staged.unlink(missing_ok=True)
    return path


def frame_at(scene: Scene, t: np.ndarray, theta: np.ndarray, x: np.ndarray,
             at_s: float) -> np.ndarray:
    """The frame (RGB) of the trajectory's video nearest `at_s` seconds."""
    k = int(round(at_s * scene.fps))
    for index, image in enumerate(frames(scene, t, theta, x)):
        if index == k:
            return image
    raise InputError(f"the video ends before {at_s:g} s (at {t[-1]:.2f} s)")


def write_still(path: Path, image: np.ndarray) -> Path:
    """One frame (RGB) as a PNG at `path`."""
    ok, encoded = cv2.imencode(".png", cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
    if not ok:
        raise InputError(f"{path}: OpenCV cannot encode the frame as PNG")
    atomic.write_bytes(Path(path), encoded.tobytes())
    return Path(path)
