"""Hydra callbacks: create the MLflow store once, before parallel jobs start."""

from __future__ import annotations

from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig


class CreateTrackingStore(Callback):
    """Creates the SQLite store and experiment before a multirun's workers race to do it."""

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        """Validate the base config and create its tracking store."""
        from pipeline.config import validate
        from pipeline.errors import exit_on_input_error
        from pipeline.job import tracking_uri

        @exit_on_input_error
        def create() -> None:
            cfg = validate(config)
            if cfg.tracking.enabled:
                from pipeline.tracking import ensure_store

                uri, artifacts = tracking_uri(cfg)
                ensure_store(uri, cfg.tracking.experiment, artifacts)

        create()
