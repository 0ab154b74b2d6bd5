"""Loading a composed config into its schema: validation (OmegaConf's types, unknown keys and
Enum choices; the fields' bounds; the relations between fields), params.yaml, and `compose`,
Hydra's composition of `conf/` (`pipeline.config.composition`) validated."""

from __future__ import annotations

import math
from dataclasses import fields, is_dataclass
from pathlib import Path
from typing import Any

import yaml
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from pipeline.config.composition import compose_raw
from pipeline.config.experiment import Config, plain
from pipeline.config.relations import RELATIONS, refuse
from pipeline.config.robustness import RobustnessConfig
from pipeline.config.user_files import DVC_DEPS, check_dvc_deps
from stages.errors import InputError

# Composed nodes the schema leaves out: Hydra's own, and what DVC's stages depend on
NOT_SCHEMA = ("hydra", DVC_DEPS)


def _check_bounds(node: Any, name: str) -> None:
    """Every number of a validated dataclass tree finite and inside its field's bound."""
    for f in fields(node):
        value, where = getattr(node, f.name), f"{name}.{f.name}" if name else f.name
        if is_dataclass(value):
            _check_bounds(value, where)
            continue
        if isinstance(value, dict):
            for key, item in value.items():
                if is_dataclass(item):
                    _check_bounds(item, f"{where}.{plain(key)}")
            continue
        bound = f.metadata.get("bound")
        items = [(f"{where}[{i}]", v) for i, v in enumerate(value)] if isinstance(value, list) \
            else [(where, value)]
        for item_name, item in items:
            if isinstance(item, bool) or not isinstance(item, int | float):
                continue
            if item == math.inf and bound is not None and bound.infinite_allowed:
                continue
            if not math.isfinite(item):
                refuse(item_name, item, "a finite number")
            if bound is not None and not bound.admits(item):
                kind = "an integer" if isinstance(item, int) else "a value"
                refuse(item_name, item, bound.describe().replace("a value", kind, 1))


def validate(raw: Any, schema: type = Config, node: str = "") -> Any:
    """Validate a composed config (DictConfig or plain dict) against the schema (a dataclass);
    `node` is where it sits in the whole config (e.g. "tracking"), for the error's key."""
    if not isinstance(raw, dict):
        # Drop the hydra node before resolving: outside a job, ${hydra.job.num} has no value.
        raw = OmegaConf.masked_copy(raw, [k for k in raw if k not in NOT_SCHEMA])
        raw = OmegaConf.to_container(raw, resolve=True)
    container = {k: v for k, v in raw.items() if k not in NOT_SCHEMA}
    try:
        merged = OmegaConf.merge(OmegaConf.structured(schema), container)
        config = OmegaConf.to_object(merged)
    except OmegaConfBaseException as error:
        key = getattr(error, "full_key", None) or "?"
        message = str(error).splitlines()[0]
        raise InputError(f"config {node + '.' if node else ''}{key}: {message}") from None
    assert isinstance(config, schema)
    _check_bounds(config, node)
    if schema in RELATIONS:
        RELATIONS[schema](config, node)
    return config


def load_params(path: Path | str) -> Config:
    """Load and validate a composed config file such as `params.yaml`."""
    path = Path(path)
    try:
        raw = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as error:
        raise InputError(f"{path}: cannot read a YAML config ({error})") from None
    if not isinstance(raw, dict):
        raise InputError(f"{path}: expected a mapping of config groups")
    check_dvc_deps(raw, path)
    return validate(raw)


def compose(overrides: list[str] | None = None) -> Config:
    """Compose `conf/` with Hydra overrides and validate it (tests, tools, DVC entry points)."""
    return validate(compose_raw("config", overrides))


def compose_robustness(overrides: list[str] | None = None) -> RobustnessConfig:
    """Compose conf/robustness.yaml with Hydra overrides and validate it."""
    return validate(compose_raw("robustness", overrides), RobustnessConfig)
