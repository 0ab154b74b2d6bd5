"""params.yaml, `conf/` composed: `python -m pipeline.dvc_params` (`make params`).

DVC's stages read it (`dvc exp run -S ...` rewrites it the same way, through DVC's Hydra
composition), and a test keeps it equal to a fresh compose of `conf/`.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from pipeline import atomic
from pipeline.config import compose
from pipeline.project import PROJECT_ROOT

PARAMS = Path("params.yaml")
HEADER = "# Generated from conf/ by `python -m pipeline.dvc_params`; do not edit.\n"


def composed_params(overrides: list[str] | None = None) -> dict:
    """`conf/` composed, as plain data; with no overrides, what params.yaml holds."""
    return compose(overrides).as_dict()


def write_params(path: Path, overrides: list[str] | None = None) -> None:
    """Regenerate params.yaml from conf/ (DVC's `exp run -S` does the same through Hydra)."""
    atomic.write_text(path, HEADER + yaml.safe_dump(composed_params(overrides), sort_keys=False))


if __name__ == "__main__":
    write_params(PROJECT_ROOT / PARAMS)
