"""The settings of a trial's execution on the robot."""

from __future__ import annotations

from pipeline.config import Config
from stages.execute.settings import ExecutionSettings

# The balance phase runs this much longer than success needs, so a catch that is then lost
# shows as lost.
BALANCE_MARGIN_S = 1.5


def execution(config: Config) -> ExecutionSettings:
    """How a trial runs: the capture region and the length of the balancing phase."""
    return ExecutionSettings(
        capture_angle=config.capture.angle_rad, capture_velocity=config.capture.velocity_rad_s,
        balance_s=config.success.hold_s + BALANCE_MARGIN_S,
    )
