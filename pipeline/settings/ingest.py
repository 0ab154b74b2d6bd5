"""The settings of ingestion: a demonstration's rescaling, a video's tracking, the synthetic
balancing data's pendulum."""

from __future__ import annotations

from pipeline.colors import parse_color
from pipeline.config import Config
from pipeline.settings.robot import robot_pendulum_length
from stages.ingest.markers import MarkerColor
from stages.ingest.video import VideoSettings


def demo_pendulum_length(config: Config) -> float:
    """The length of the demonstrated swing-up's pendulum (Eq. 1's l of its dynamics)."""
    d = config.demo
    return d.demonstrator.length_m if d.length_m is None else d.length_m


def demo_length_ratio(config: Config) -> float:
    """How many times the demonstration's pendulum the one it is rescaled to is (1: none)."""
    d = config.demo
    if not d.rescale:
        return 1.0
    target = robot_pendulum_length(config) if d.rescale_to_m is None else d.rescale_to_m
    return target / demo_pendulum_length(config)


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


def balancing_length(config: Config) -> float:
    """The pendulum the synthetic balancing data are recorded with: the robot's (§5)."""
    human = config.demo.demonstrator
    return robot_pendulum_length(config) if human.balance_length_m is None \
        else human.balance_length_m
