"""Names of `stages.ingest`, loaded on first use (`lazy_loader`): see `__init__.py`."""

from .balancing import ingest_balancing
from .demonstration import MIN_SWING_S, demonstration_of, ingest_demonstration
from .froude import froude_rescaled
from .markers import MarkerColor
from .recording import COLUMNS, read_recording
from .rts_smoothing import smooth_white_jerk, white_jerk_path
from .smoothing import smooth
from .video import (
    MarkerTracks,
    TrackedVideo,
    VideoSettings,
    open_video,
    track_video,
    video_frames,
)

__all__ = [
    "COLUMNS", "MIN_SWING_S", "MarkerColor", "MarkerTracks", "TrackedVideo", "VideoSettings",
    "demonstration_of", "froude_rescaled", "ingest_balancing", "ingest_demonstration",
    "open_video", "read_recording", "smooth", "smooth_white_jerk", "track_video", "video_frames",
    "white_jerk_path",
]
