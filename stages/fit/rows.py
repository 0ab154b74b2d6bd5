"""Training rows: one trial's swing-up frames as the robot observed them, smoothed offline."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stages.ingest.smoothing import smooth
from stages.vocabulary import FRAME_DT, TrialRecord

# Columns of a training row: the trial and frame k, the state and command at frame k, and
# theta, theta_dot at frame k+1.
ROW_COLUMNS = ("trial", "frame", "theta", "theta_dot", "x", "x_dot", "u", "theta_next",
               "theta_dot_next")
# The indices of the columns the fits read.
TRIAL, FRAME, THETA_K, THETA_DOT_K, U_K, THETA_NEXT, THETA_DOT_NEXT = 0, 1, 2, 3, 6, 7, 8


@dataclass(frozen=True)
class TrialSmoothing:
    """How a trial's vision measurements become states (conf/model `trial_smoother`).

    "spline": smoothing splines with penalty `lam`; "white_jerk": the RTS smoother with a
    white-jerk prior (`stages.ingest.rts_smoothing`), its spectral densities `jerk_psd` and
    the camera's noise `noise_sd`, each for (theta, x).
    """

    smoother: str
    lam: float | None
    jerk_psd: tuple[float, float]
    noise_sd: tuple[float, float]

    def states(self, record: TrialRecord) -> np.ndarray:
        """The trial's states at frame times, estimated offline from its vision measurements."""
        t, (theta, x) = record.measured_t, record.measured.T
        if self.smoother == "white_jerk":
            # Imported here: filterpy takes 1.4 s to import, and of the stages that read trial
            # rows only the trial's smooths them.
            from stages.ingest.rts_smoothing import smooth_white_jerk

            return smooth_white_jerk(t, theta, x, record.t, self.jerk_psd, self.noise_sd)
        if self.smoother == "spline":
            return smooth(t, theta, x, at=record.t, lam=self.lam)[0]
        raise ValueError(f"unknown trial smoother {self.smoother!r}")


def training_rows(record: TrialRecord, trial: int, smoothing: TrialSmoothing,
                  after_plan_s: float = 0.0, hand_from: str = "commands") -> np.ndarray:
    """Regression rows from one trial's swing-up segment, as the robot itself observed it.

    u is the commanded hand acceleration (the paper's), or with `hand_from` "encoders" the
    acceleration the hand really made over the frame (its joint sensors'; beyond the paper,
    see `fit_servo`).

    States come from smoothing the trial's vision measurements offline (`smoothing`; they
    are stamped at capture time, so the delay drops out). Kept: open-loop frames before the
    balance controller took over, not at the workspace limit, and inside the span the
    measurements cover, plus up to `after_plan_s` of the free swing after the plan when the
    balance controller never took over (the hand parking gently: the same region of states,
    other hand motions). Frames after the switch (or after the pendulum was lost) are left out:
    the balance controller's large commands are not followed by the hand, and they corrupt
    the fit.
    """
    states_at = smoothing.states(record)
    if record.switch_frame >= 0:
        last = record.switch_frame
    else:
        last = record.open_loop_frames + int(round(after_plan_s / FRAME_DT))
    covered = record.t + FRAME_DT <= record.measured_t[-1] - 0.05
    frames = np.arange(min(last, record.commanded.size))
    keep = frames[covered[frames] & ~record.at_limit[frames] & ~record.at_limit[frames + 1]]
    if keep.size == 0:
        return np.empty((0, len(ROW_COLUMNS)))
    hand = record.hand_accel if hand_from == "encoders" else record.commanded
    return np.column_stack([
        np.full(keep.size, trial), keep, states_at[keep], hand[keep],
        states_at[keep + 1, 0], states_at[keep + 1, 1],
    ])
