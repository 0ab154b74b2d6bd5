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

from pipeline.dvc_stages import UNROLLED_TRIALS
from pipeline.dvcfile import dvc_files, module_file
from pipeline.project import CODE_FOLDERS, PROJECT_ROOT
from pipeline.steps.sequence import STEPS, TRIAL_STEPS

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


def _committed_dvc_files() -> set[Path]:
    """The dvc.yaml files git holds (or would add), relative to the project root."""
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "--", "dvc.yaml",
                             "*/dvc.yaml"], cwd=PROJECT_ROOT, capture_output=True, text=True,
                            check=True).stdout.split()
    return {Path(name) for name in listed}


def test_the_dvc_yaml_files_are_the_ones_the_step_sequence_writes():
    """The root dvc.yaml and each trial step's, as `python -m pipeline.dvcfile` writes them,
    and no other: a stage folder of a trial or step that no longer exists would still run."""
    files = dvc_files()
    stale = [p.as_posix() for p, text in files.items()
             if not (PROJECT_ROOT / p).is_file() or (PROJECT_ROOT / p).read_text() != text]
    assert not stale, f"stale, run `make params` (python -m pipeline.dvcfile): {stale}"
    assert _committed_dvc_files() == set(files)
    assert len(files) == 1 + len(TRIAL_STEPS) * UNROLLED_TRIALS


# Imports a stage's entry point and its step's module, as the stage's process does, then every
# project module a loaded module imports inside a function (which may run in the stage: the
# nonparametric model's LWR, say), until no new one loads; prints the project files loaded.
IMPORTED = """
import ast, importlib, json, sys
from pathlib import Path
root = Path.cwd().resolve()
for name in sys.argv[1:]:
    importlib.import_module(name)
def project_files():
    found = {}
    for module in list(sys.modules.values()):
        path = getattr(module, "__file__", None)
        if path and any(Path(path).resolve().is_relative_to(root / package)
                        for package in ("pipeline", "stages")):
            found[Path(path).resolve()] = module
    return found
done = set()
while set(project_files()) - done:
    for path in set(project_files()) - done:
        done.add(path)
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef):
                for inner in ast.walk(node):
                    if isinstance(inner, ast.ImportFrom) and inner.module.split(".")[0] in (
                            "pipeline", "stages"):
                        importlib.import_module(inner.module)
print(json.dumps(sorted(p.relative_to(root).as_posix() for p in project_files())))
"""


def _stages() -> list[tuple[str, dict]]:
    """Every stage of the dvc.yaml files, by the name DVC gives it (`fit@1` for a one-item
    foreach over trial 1)."""
    found = []
    for path in sorted(_committed_dvc_files()):
        for name, body in yaml.safe_load((PROJECT_ROOT / path).read_text())["stages"].items():
            items = body.get("foreach", [None])
            found += [(name if item is None else f"{name}@{item}", body.get("do", body))
                      for item in items]
    return found


def _step_stages() -> dict[str, list[dict]]:
    """The stages of each step (a trial step's of every trial), by the step's name."""
    by_step: dict[str, list[dict]] = {}
    for _, stage in _stages():
        words = stage["cmd"].split()
        if words[words.index("-m") + 1] != "pipeline.dvc_report":
            by_step.setdefault(words[words.index("-m") + 2], []).append(stage)
    return by_step


def _code_deps(stage: dict) -> set[str]:
    """The deps of a stage that are project code (files, or a folder for the report)."""
    return {dep for dep in stage["deps"] if dep.split("/")[0] in PACKAGES}


def test_every_step_has_its_stages():
    """A stage per job step, and per trial step one for each unrolled trial."""
    counts = {name: len(stages) for name, stages in _step_stages().items()}
    assert counts == {name: UNROLLED_TRIALS if step.trial else 1 for name, step in STEPS.items()}


@pytest.mark.parametrize("name", list(STEPS))
def test_a_stage_depends_on_exactly_the_modules_its_process_imports(name):
    """Each stage of a step lists as deps every project module its process imports (its entry
    point, its step's module, what they import, at the top or in a function) and no other
    file, and no folder: a new import cannot slip past DVC, and a change to another step's
    code leaves the stage up to date. A trial step's stages run the same code."""
    stages = _step_stages()[name]
    words = stages[0]["cmd"].split()
    modules = [words[words.index("-m") + 1], STEPS[name].module]
    done = subprocess.run([sys.executable, "-c", IMPORTED, *modules], cwd=PROJECT_ROOT,
                          capture_output=True, text=True, timeout=300, check=True)
    imported = set(json.loads(done.stdout))
    assert [_code_deps(stage) for stage in stages] == [imported] * len(stages)


def test_the_report_depends_on_the_code_its_summary_digests():
    """The report's summary records `code_digest`, a hash of every module: it depends on the
    code folders whole, and on every key of params.yaml (the summary holds the config)."""
    report = dict(_stages())["report"]
    assert _code_deps(report) == set(CODE_FOLDERS)
    assert report["params"] == [{"params.yaml": None}]


def test_the_declared_params_are_keys_of_the_config():
    """Every params entry of a step's stage names a key of params.yaml."""
    params = yaml.safe_load((PROJECT_ROOT / "params.yaml").read_text())
    for name, stage in _stages():
        for key in stage["params"]:
            if isinstance(key, str):
                node = params
                for part in key.split("."):
                    assert isinstance(node, dict) and part in node, f"{name}: {key}"
                    node = node[part]


def test_no_module_imports_one_that_imports_it_back():
    """The project's import graph (imports at the top and in functions, each module named; a
    package's own __init__ re-exporting its modules aside) has no cycle."""
    modules = {}
    for path in _sources(*PACKAGES):
        parts = path.relative_to(PROJECT_ROOT).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        named = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                named |= {f"{node.module}.{a.name}" for a in node.names} | {node.module}
            elif isinstance(node, ast.Import):
                named |= {a.name for a in node.names}
        modules[name] = {m for m in named if module_file(m) and m != name
                         and not name.startswith(f"{m}.")}
    cycles = []

    def visit(name: str, trail: list[str]) -> None:
        """Depth first from `name`, recording each way back into the trail."""
        for imported in sorted(modules.get(name, ())):
            if imported in trail:
                cycles.append(trail[trail.index(imported):] + [imported])
            elif imported not in done:
                visit(imported, [*trail, imported])
        done.add(name)

    done: set[str] = set()
    for name in sorted(modules):
        if name not in done:
            visit(name, [name])
    assert not cycles, cycles[:5]
