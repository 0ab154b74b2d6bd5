"""Stage `execute`: run one trial on the simulated robot (§3, §5).

The hand follows commanded accelerations open loop (the demonstrated hand motion for
imitation, the plan afterwards) through an imperfect servo; vision sees (theta, x) at 60 Hz
with noise and delay; a Kalman filter predicts the present state; when the *estimated* state
enters the capture region the LQR balance policy (Eq. 5) takes over. Every command (open loop,
balance or parking) passes the hand's safety envelope: within its acceleration limit, and never
more than it can still brake to a stop inside its workspace (`braking_envelope`).
"""

from stages.execute.envelope import braking_envelope
from stages.execute.servos import HandServo, MassServo, ModelServo
from stages.execute.trial import PARK_BANDWIDTH, ExecutionSettings, execute
from stages.execute.vision import vision_timing

__all__ = [
    "ExecutionSettings", "HandServo", "MassServo", "ModelServo", "PARK_BANDWIDTH",
    "braking_envelope", "execute", "vision_timing",
]
