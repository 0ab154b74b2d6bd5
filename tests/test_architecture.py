"""The code's shape: dependencies one way, __init__ files that re-export, no private name used
outside its module, and dvc.yaml generated from the step sequence with complete deps."""

from __future__ import annotations

import ast
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from pipeline.dvcfile import dvc_yaml, module_file
from pipeline.project import PROJECT_ROOT

PACKAGES = ("pipeline", "stages")
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def _sources(*folders: str) -> list[Path]:
    """The project's Python files under these folders."""
    return sorted(p for folder in folders for p in (PROJECT_ROOT / folder).rglob("*.py"))


def _lint_imports(root: Path) -> subprocess.CompletedProcess:
    """import-linter's contracts (pyproject.toml) checked on the code under `root`."""
    env = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run([str(LINT_IMPORTS), "--no-cache"], cwd=root, env=env,
                          capture_output=True, text=True, timeout=300)


def test_the_import_contracts_hold():
    result = _lint_imports(PROJECT_ROOT)
    assert result.returncode == 0, result.stdout[-3000:]


def test_the_contract_breaks_when_a_stage_imports_pipeline(tmp_path):
    for name in ("pipeline", "stages"):
        shutil.copytree(PROJECT_ROOT / name, tmp_path / name,
                        ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(PROJECT_ROOT / "pyproject.toml", tmp_path)
    stage = tmp_path / "stages" / "plan" / "__init__.py"
    stage.write_text(stage.read_text() + "\nimport pipeline.config  # noqa: E402, F401\n")
    result = _lint_imports(tmp_path)
    assert result.returncode != 0
    assert "stages import nothing from pipeline BROKEN" in result.stdout


def _is_re_export(node: ast.stmt) -> bool:
    """A docstring, an import or the `__all__` list."""
    if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant):
        return True
    if isinstance(node, ast.Import | ast.ImportFrom):
        return True
    return isinstance(node, ast.Assign) and [getattr(t, "id", None) for t in node.targets] \
        == ["__all__"]


@pytest.mark.parametrize("path", [p for p in _sources(*PACKAGES) if p.name == "__init__.py"],
                         ids=lambda p: p.relative_to(PROJECT_ROOT).as_posix())
def test_an_init_file_only_re_exports(path):
    logic = [node.lineno for node in ast.parse(path.read_text()).body if not _is_re_export(node)]
    assert not logic, f"{path.relative_to(PROJECT_ROOT)} holds code at lines {logic}"


def _private_uses(path: Path) -> list[str]:
    """`from project.module import _name` and `module._name` of an imported project module."""
    tree = ast.parse(path.read_text())
    modules: set[str] = set()  # local names bound to project modules
    uses = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and \
                node.module.split(".")[0] in PACKAGES:
            for alias in node.names:
                if alias.name.startswith("_"):
                    uses.append(f"{node.lineno}: from {node.module} import {alias.name}")
                elif module_file(f"{node.module}.{alias.name}"):
                    modules.add(alias.asname or alias.name)
        elif isinstance(node, ast.Import):
            modules.update((a.asname or a.name).split(".")[0] for a in node.names
                           if a.name.split(".")[0] in PACKAGES)
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_") \
                and not node.attr.startswith("__") and isinstance(node.value, ast.Name) \
                and node.value.id in modules:
            uses.append(f"{node.lineno}: {node.value.id}.{node.attr}")
    return uses


def test_no_private_name_is_used_outside_its_module():
    uses = {p.relative_to(PROJECT_ROOT).as_posix(): found
            for p in _sources(*PACKAGES, "tests") if (found := _private_uses(p))}
    assert not uses, uses


def test_dvc_yaml_is_the_one_the_step_sequence_writes():
    assert (PROJECT_ROOT / "dvc.yaml").read_text() == dvc_yaml(), \
        "dvc.yaml is stale: run `make params` (python -m pipeline.dvcfile)"


IMPORTED = """
import importlib, json, sys
from pathlib import Path
entry, stage = sys.argv[1], sys.argv[2]
importlib.import_module(entry)
if stage:
    from pipeline.dvc_stages import STAGES
    for step in STAGES[stage]:
        importlib.import_module(step.module)
root = Path.cwd().resolve()
files = set()
for module in list(sys.modules.values()):
    path = getattr(module, "__file__", None)
    if path and Path(path).resolve().is_relative_to(root):
        files.add(Path(path).resolve().relative_to(root).as_posix())
print(json.dumps(sorted(f for f in files if f.startswith(("pipeline/", "stages/")))))
"""


def _stages() -> list[tuple[str, dict]]:
    """dvc.yaml's stages, a trial stage as its first trial."""
    stages = yaml.safe_load((PROJECT_ROOT / "dvc.yaml").read_text())["stages"]
    return [(name, body.get("do", body)) for name, body in stages.items()]


@pytest.mark.parametrize(("name", "stage"), _stages(), ids=[n for n, _ in _stages()])
def test_a_stage_lists_every_module_its_entry_point_imports(name, stage):
    """What the stage's process may import (its entry, then its steps' modules, as `Step.run`
    does), each a file in the stage's deps or in a
    folder among them: a new import cannot slip past DVC."""
    words = stage["cmd"].split()
    entry = words[words.index("-m") + 1]
    step = words[words.index("-m") + 2] if len(words) > words.index("-m") + 2 else ""
    done = subprocess.run([sys.executable, "-c", IMPORTED, entry, step], cwd=PROJECT_ROOT,
                          capture_output=True, text=True, timeout=300, check=True)
    folders = tuple(f"{dep}/" for dep in stage["deps"] if (PROJECT_ROOT / dep).is_dir())
    missing = sorted(f for f in set(json.loads(done.stdout)) - set(stage["deps"])
                     if not f.startswith(folders))
    assert not missing, f"{name}: deps miss {missing}"
