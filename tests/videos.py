"""The demonstration videos `pipeline.video_render` draws, encoded as phones and cameras do.

A phone writes H.264, which OpenCV's wheels decode but do not encode; PyAV (a test dependency)
encodes the renderer's frames as H.264 in an MP4 or MPEG-4 part 2 in an AVI, so the tracking is
measured on the codecs users bring.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import av
import numpy as np

from pipeline.video_render import Scene, frames

CODECS = {".mp4": "libx264", ".avi": "mpeg4"}  # PyAV's encoder by the file's suffix


def encode(path: Path, scene: Scene, t: np.ndarray, theta: np.ndarray, x: np.ndarray) -> Path:
    """Encode the trajectory's video at `path` (the codec from its suffix, CODECS)."""
    codec = CODECS[Path(path).suffix]
    with av.open(str(path), "w") as container:
        stream = container.add_stream(codec, rate=Fraction(scene.fps).limit_denominator())
        stream.width, stream.height, stream.pix_fmt = scene.width, scene.height, "yuv420p"
        if codec == "libx264":
            stream.options = {"preset": "veryfast"}  # the tests' time; the codec is still H.264
        else:
            stream.bit_rate = 8_000_000  # MPEG-4 part 2's default (200 kbit/s) smears markers
        for image in frames(scene, t, theta, x):
            for packet in stream.encode(av.VideoFrame.from_ndarray(image, format="rgb24")):
                container.mux(packet)
        for packet in stream.encode():
            container.mux(packet)
    return path


def rms(a: np.ndarray, b: np.ndarray) -> float:
    """Root mean square of a - b over their common length."""
    n = min(len(a), len(b))
    return float(np.sqrt(np.mean((np.asarray(a[:n]) - np.asarray(b[:n])) ** 2)))
