"""Which hand acceleration a training row's u is: the commanded one, or the encoders' (auto)."""

from __future__ import annotations

from stages.fit.parametric import eq1_residual
from stages.fit.rows import TrialSmoothing, training_rows
from stages.vocabulary import TrialRecord

HAND_SOURCES = ("commands", "encoders")  # what a training row's u can be


def hand_source(record: TrialRecord, smoothing: TrialSmoothing, after_plan_s: float,
                angle_at: str, window: int, ratio: float) -> tuple[str, dict[str, float]]:
    """What the task model's u is, chosen on the first trial: (source, both residuals).

    Beyond the paper (model.hand_from = auto): the paper's commanded acceleration unless
    Eq. 1 fitted with it leaves more than `ratio` times the residual it leaves fitted with the
    hand's own (encoder) acceleration, i.e. unless the servo's lag is more than the model can
    absorb; then the encoders', the plan driving the hand through the identified servo
    (`stages.fit.fit_servo`). The residuals are in rad/s.
    """
    residuals = {source: eq1_residual(training_rows(record, 1, smoothing, after_plan_s, source),
                                      angle_at, window) for source in HAND_SOURCES}
    lagging = residuals["commands"] > ratio * residuals["encoders"]
    return ("encoders" if lagging else "commands"), residuals
