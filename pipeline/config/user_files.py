"""The config keys that name a user's files, and params.yaml's `dvc_deps`, through which DVC's
stages depend on those files however the keys are set (params.yaml, `dvc exp run -S`).

DVC's templating cannot take a null, so `dvc_deps` (conf/config.yaml) holds, for each key, its
file or, where it is null, `unset.None`, a file every step's stage depends on anyway. Hydra
resolves it wherever it composes conf/: DVC's own composition for `dvc exp run -S`,
`make params` for params.yaml. It is DVC's alone: a job's config leaves it out.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from stages.errors import InputError

DVC_DEPS = "dvc_deps"  # params.yaml's node
# params.yaml's dvc_deps entry of each key that names a user's file
USER_FILES = {"demo_path": "demo.path", "demo_balance_path": "demo.balance_path",
              "demo_video_path": "demo.video.path", "robot_path": "robot.path"}


def dvc_entry(key: str) -> str:
    """The dvc_deps entry of config key `key` (one of USER_FILES')."""
    return next(name for name, named in USER_FILES.items() if named == key)


def selected(raw: dict, key: str) -> Any:
    """The value of dotted `key` in a plain config, None where a node on the way is missing."""
    node: Any = raw
    for part in key.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def check_dvc_deps(raw: dict, path: Path) -> None:
    """A params.yaml's dvc_deps name each user's file its keys name (nothing to check in a
    config without them): else DVC would not see a change to the file."""
    deps = raw.get(DVC_DEPS)
    if not isinstance(deps, dict):
        return
    for name, key in USER_FILES.items():
        named = selected(raw, key)
        expected = named if named is not None else selected(deps, "unset.None")
        if deps.get(name) != expected:
            raise InputError(f"{path}: {DVC_DEPS}.{name} = {deps.get(name)!r}, but {key} is "
                             f"{named!r}: DVC would not see the file change; run `make params`")
