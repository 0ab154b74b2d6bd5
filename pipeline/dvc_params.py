"""params.yaml, `conf/` composed: `python -m pipeline.dvc_params` (`make params`).

DVC's stages read it (`dvc exp run -S ...` rewrites it the same way, through DVC's Hydra
composition), and a test keeps it equal to a fresh compose of `conf/`. It holds the validated
config and `dvc_deps` (`pipeline.config.user_files`). The keys that name a user's files are
kept from the params.yaml it replaces, so that setting one there and running `make params`
makes its file a dep of the stages that read it; any other edit of params.yaml belongs in conf/.
"""

from __future__ import annotations

from pathlib import Path

import yaml
from omegaconf import OmegaConf

from pipeline import atomic
from pipeline.config import compose_raw, validate
from pipeline.config.user_files import DVC_DEPS, USER_FILES, selected
from pipeline.errors import exit_on_input_error
from pipeline.project import PROJECT_ROOT

PARAMS = Path("params.yaml")
HEADER = "# Generated from conf/ by `python -m pipeline.dvc_params`; do not edit.\n"


def composed_params(overrides: list[str] | None = None) -> dict:
    """`conf/` composed, as plain data, `dvc_deps` resolved; with no overrides, what
    params.yaml holds."""
    raw = compose_raw("config", overrides)
    return {**validate(raw).as_dict(),
            DVC_DEPS: OmegaConf.to_container(raw[DVC_DEPS], resolve=True)}


def kept_files(path: Path) -> list[str]:
    """Overrides for the user's files the params.yaml at `path` names (none if unreadable)."""
    try:
        raw = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError):
        return []
    named = {key: selected(raw, key) for key in USER_FILES.values()} if isinstance(raw, dict) \
        else {}
    # quoted for Hydra's grammar, which reads a path's `#` or `,` only in quotes
    return [f"{key}='{quoted(value)}'" for key, value in named.items() if isinstance(value, str)]


def quoted(value: str) -> str:
    """`value` inside a single-quoted Hydra override value (its quotes escaped)."""
    return value.replace("'", "\\'")


def write_params(path: Path, overrides: list[str] | None = None) -> None:
    """Regenerate params.yaml from conf/ (DVC's `exp run -S` does the same through Hydra)."""
    atomic.write_text(path, HEADER + yaml.safe_dump(composed_params(overrides), sort_keys=False))


@exit_on_input_error
def main() -> None:
    """Write params.yaml, keeping the user's files it named; say which."""
    kept = kept_files(PROJECT_ROOT / PARAMS)
    write_params(PROJECT_ROOT / PARAMS, kept)
    for override in kept:
        print(f"{PARAMS}: kept {override} (a file of yours; other settings come from conf/)")


if __name__ == "__main__":
    main()
