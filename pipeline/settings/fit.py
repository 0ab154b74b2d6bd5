"""The settings of the fit stage: the trials' smoothing into rows, the nonparametric model."""

from __future__ import annotations

from pipeline.config import Config, plain
from stages.fit.balance_design import BalanceDesign
from stages.fit.bandwidths import BandwidthSearch
from stages.fit.nonparametric import LocalModelSettings
from stages.fit.rows import TrialSmoothing
from stages.vocabulary import FRAME_DT


def trial_smoothing(config: Config) -> TrialSmoothing:
    """How the robot's trials are smoothed into the task model's training rows; the camera's
    noise is the robot's own (`robot.vision`)."""
    m, vision = config.model, config.robot.vision
    return TrialSmoothing(smoother=plain(m.trial_smoother), lam=m.trial_smoothing,
                          jerk_psd=tuple(m.trial_jerk_psd),
                          noise_sd=(vision.angle_noise_rad, vision.position_noise_m))


def local_model(config: Config) -> LocalModelSettings:
    """The nonparametric model's settings."""
    m = config.model.lwr
    search = BandwidthSearch(tuple(m.search.multipliers), m.search.folds, m.search.sweeps,
                             plain(m.search.split), plain(m.search.rule))
    fixed = None if m.bandwidths is None else tuple(m.bandwidths)
    return LocalModelSettings(ridge=m.ridge, cutoff=m.cutoff, oversmoothing=m.oversmoothing,
                              search=search, bandwidths=fixed, inputs=tuple(plain(m.inputs)),
                              required=tuple(plain(m.required)), local_form=plain(m.local_form))


def balance_design(config: Config) -> BalanceDesign:
    """The balance controller's design (`balance`): the catch's Eq. 4 weights, the hold's from
    `balance.hold.after_s` after the take-over (none: the catch's throughout), Eq. 3's form."""
    b = config.balance
    hold = b.hold
    return BalanceDesign(q=list(b.q), r=b.r, hand_state_terms=b.hand_state_terms,
                         hold_q=None if hold is None else list(hold.q),
                         hold_after_frames=0 if hold is None else round(hold.after_s / FRAME_DT))
