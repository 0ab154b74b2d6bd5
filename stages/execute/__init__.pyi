"""Names of `stages.execute`, loaded on first use (`lazy_loader`): see `__init__.py`."""

from .envelope import braking_envelope
from .servos import HandServo, MassServo, ModelServo
from .settings import ExecutionSettings
from .trial import PARK_BANDWIDTH, execute
from .vision import vision_timing

__all__ = [
    "ExecutionSettings", "HandServo", "MassServo", "ModelServo", "PARK_BANDWIDTH",
    "braking_envelope", "execute", "vision_timing",
]
