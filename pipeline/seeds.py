"""The random streams of a config's seed: one per use, so that adding one moves no other."""

from __future__ import annotations

import numpy as np

from pipeline.config import Config

DEMO_SEED = 1  # the synthetic demonstrator's recording noise
TRIAL_SEED = 2  # each trial's vision noise (index: the trial)
CEM_SEED = 3  # the model-free baseline's draws of candidates (`pipeline.cem`)


def rng_for(config: Config, stream: int, index: int = 0) -> np.random.Generator:
    """A random generator determined by the config's seed, a stream and an index."""
    return np.random.default_rng([config.seed, stream, index])
