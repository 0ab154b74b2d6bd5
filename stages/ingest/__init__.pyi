"""Names of `stages.ingest`, loaded on first use (`lazy_loader`): see `__init__.py`."""

from .balancing import ingest_balancing
from .demonstration import MIN_SWING_S, demonstration_from, ingest_demonstration
from .froude import froude_rescaled
from .recording import COLUMNS, read_recording
from .smoothing import smooth

__all__ = [
    "COLUMNS", "MIN_SWING_S", "demonstration_from", "froude_rescaled", "ingest_balancing",
    "ingest_demonstration", "read_recording", "smooth",
]
