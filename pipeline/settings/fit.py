"""The settings of the fit stage: the trials' smoothing into rows, the nonparametric model."""

from __future__ import annotations

from pipeline.config import Config, plain
from stages.fit.bandwidths import BandwidthSearch
from stages.fit.nonparametric import LocalModelSettings
from stages.fit.rows import TrialSmoothing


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
