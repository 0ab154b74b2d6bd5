"""Hydra callbacks: check or create the MLflow store once, before parallel jobs start."""

from __future__ import annotations

from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from pipeline.config import TrackingConfig, validate
from pipeline.errors import exit_on_input_error
from pipeline.tracking.store import ensure_store
from pipeline.tracking.worker import tracking_uri


class CreateTrackingStore(Callback):
    """Creates the SQLite store and experiment before a multirun's workers race to do it.

    For a server URI it checks the server instead, so an unreachable one stops the sweep with
    one line before any job folder exists. Hydra turns an exception raised here into a warning
    and carries on; the InputError becomes SystemExit(2), which Hydra lets through.
    """

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        """Validate the base config's tracking settings and create its tracking store."""

        @exit_on_input_error
        def create() -> None:
            """Only the tracking node: the rest may need a sweep's values (a swept robot.path)
            and is checked per job (and by pipeline.run's preflight). The hydra node is left
            out unresolved: at multirun start `hydra.job.num` is unset."""
            raw = OmegaConf.to_container(config, resolve=False)
            tracking = validate(raw.get("tracking") or {}, TrackingConfig, "tracking")
            if tracking.enabled:
                uri, artifacts = tracking_uri(tracking)
                ensure_store(uri, tracking.experiment, artifacts)

        create()
