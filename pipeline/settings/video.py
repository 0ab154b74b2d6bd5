"""How a video demonstration is tracked (`demo.video`)."""

from __future__ import annotations

from pipeline.colors import parse_color
from pipeline.config import Config
from stages.ingest.markers import MarkerColor
from stages.ingest.video import VideoSettings


def video(config: Config) -> VideoSettings:
    """How the video of `demo.video.path` is tracked (colours validated with the config)."""
    v = config.demo.video

    def marker(value: object) -> MarkerColor:
        """One marker's colour and what counts as its pixel."""
        rgb = parse_color(value)
        assert rgb is not None  # the config's validation refused any other value
        return MarkerColor(rgb, v.hue_tolerance_deg, v.min_saturation, v.min_value,
                           v.min_area_px)

    return VideoSettings(hand=marker(v.hand_color), tip=marker(v.tip_color),
                         marker_distance_m=v.marker_distance_m,
                         max_lost_fraction=v.max_lost_fraction,
                         max_distance_variation=v.max_distance_variation,
                         start_s=v.start_s, end_s=v.end_s)
