"""The settings of the nonparametric model's cross-validated bandwidth search.

Apart from `stages.fit.lwr`, which imports scikit-learn, so that building the settings does not.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class BandwidthSearch:
    """How cross-validation searches the bandwidths (conf/model/lwr/default.yaml `search`)."""

    multipliers: tuple[float, ...]  # candidate bandwidths, in units of each input's spread
    folds: int
    sweeps: int
    split: str  # shuffled | contiguous | trials (see `cross_validation_folds`)
    rule: str  # "one_standard_error" or "best": the candidate with the best mean score
