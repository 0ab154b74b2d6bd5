"""A job's config and trial summaries as MLflow params and metrics (plain data, no MLflow)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

MAX_PARAM_VALUE = 500  # MLflow's historical param value limit (3.x allows 6000); stay portable


def param_value(value: Any) -> str:
    """A config value as an MLflow param string (JSON for non-strings), within the limit."""
    text = value if isinstance(value, str) else json.dumps(value)
    return text[:MAX_PARAM_VALUE]


def flatten(config: dict, prefix: str = "") -> Iterator[tuple[str, str]]:
    """The nested config as (dot.key, string value) pairs."""
    for key, value in config.items():
        if isinstance(value, dict):
            yield from flatten(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", param_value(value)


def numeric(value: Any) -> float | None:
    """A metric value: numbers as float, booleans as 0/1, anything else None."""
    if isinstance(value, bool):
        return float(value)
    if isinstance(value, int | float):
        return float(value)
    return None


def trial_metrics(trial: dict) -> list[tuple[str, float, int]]:
    """Every numeric field of a trial summary as (key, value, step = the trial's number), so a
    trial's run and its job's learning curve line up in charts; None fields are left out."""
    values = ((k, numeric(v)) for k, v in trial.items() if k != "trial")
    return [(k, v, int(trial["trial"])) for k, v in values if v is not None]


def nonempty(tags: dict[str, object]) -> dict[str, str]:
    """Tags as strings, those without a value (None, '') left out."""
    return {k: str(v) for k, v in tags.items() if v is not None and str(v) != ""}
