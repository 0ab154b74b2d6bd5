"""A coloured marker in one video frame: an HSV threshold around its hue, the largest blob."""

from __future__ import annotations

import colorsys
from dataclasses import dataclass

import cv2
import numpy as np

# OpenCV's 8-bit HSV stores hue as degrees / 2 (0..179), saturation and value as 0..255.
HUE_SCALE = 0.5
HUE_LEVELS = 180
# A 5 px square opens the mask: single noisy pixels of the marker's hue never make a blob.
OPENING = np.ones((5, 5), np.uint8)


@dataclass(frozen=True)
class MarkerColor:
    """What counts as a marker's pixel: its hue within a tolerance, and at least a fraction of
    the marker colour's own saturation and brightness."""

    rgb: tuple[int, int, int]
    hue_tolerance_deg: float
    min_saturation: float  # a fraction of the marker colour's saturation
    min_value: float  # a fraction of the marker colour's value (brightness)
    min_area_px: int  # the smallest blob taken for the marker

    @property
    def hex(self) -> str:
        """The colour as #rrggbb, for messages."""
        return "#" + "".join(f"{c:02x}" for c in self.rgb)

    def mask(self, hsv: np.ndarray) -> np.ndarray:
        """The frame's pixels of this colour (an 8-bit HSV frame), opened against noise."""
        hue, saturation, value = colorsys.rgb_to_hsv(*(c / 255.0 for c in self.rgb))
        centre = hue * 360.0 * HUE_SCALE
        distance = np.abs(hsv[..., 0].astype(np.int16) - centre)
        distance = np.minimum(distance, HUE_LEVELS - distance)  # hue is circular: red wraps
        # Relative floors: a wooden stick or a brown box has an orange marker's hue, but half
        # its saturation or brightness at most, as the camera sees both in the same light.
        mask = ((distance <= self.hue_tolerance_deg * HUE_SCALE)
                & (hsv[..., 1] >= self.min_saturation * saturation * 255)
                & (hsv[..., 2] >= self.min_value * value * 255)).astype(np.uint8)
        return cv2.morphologyEx(mask, cv2.MORPH_OPEN, OPENING)


def frame_hsv(bgr: np.ndarray) -> np.ndarray:
    """A decoded (BGR) frame in HSV, smoothed first so that image noise does not split a blob."""
    return cv2.cvtColor(cv2.GaussianBlur(bgr, (5, 5), 0), cv2.COLOR_BGR2HSV)


def marker_centroid(hsv: np.ndarray, color: MarkerColor) -> tuple[float, float] | None:
    """The centroid (column, row) in pixels of the largest blob of `color`, None if none is as
    large as `color.min_area_px`."""
    count, _, stats, centroids = cv2.connectedComponentsWithStats(color.mask(hsv), connectivity=8)
    if count < 2:
        return None
    areas = stats[1:, cv2.CC_STAT_AREA]
    largest = int(np.argmax(areas))
    if areas[largest] < color.min_area_px:
        return None
    column, row = centroids[1 + largest]
    return float(column), float(row)
