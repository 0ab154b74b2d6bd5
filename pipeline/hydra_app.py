"""Hydra callbacks: check or create the MLflow store once, before parallel jobs start."""

from __future__ import annotations

from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig


class CreateTrackingStore(Callback):
    """Creates the SQLite store and experiment before a multirun's workers race to do it.

    For a server URI it checks the server instead, so an unreachable one stops the sweep with
    one line before any job folder exists. Hydra turns an exception raised here into a warning
    and carries on; the InputError becomes SystemExit(2), which Hydra lets through.
    """

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        """Validate the base config and create its tracking store."""
        from omegaconf import OmegaConf

        from pipeline.config import validate
        from pipeline.errors import exit_on_input_error
        from pipeline.job import tracking_uri

        @exit_on_input_error
        def create() -> None:
            # The hydra node is left out unresolved: at multirun start `hydra.job.num` is unset.
            raw = OmegaConf.to_container(config, resolve=False)
            raw.pop("hydra", None)
            cfg = validate(raw)
            if cfg.tracking.enabled:
                from pipeline.tracking import ensure_store

                uri, artifacts = tracking_uri(cfg)
                ensure_store(uri, cfg.tracking.experiment, artifacts)

        create()
