"""`dvc repro -f` of the default pipeline against as many no-op stages."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import yaml

from pipeline.bench.jobs import run_command, user_env
from pipeline.dvc_stages import UNROLLED_TRIALS
from pipeline.motion_cache import CACHE as MOTION_CACHE
from pipeline.project import PROJECT_ROOT
from pipeline.steps.sequence import JOB_STEPS, TRIAL_STEPS


def copy_project(target: Path) -> Path:
    """The project's files (tracked and not ignored) and its demonstrator cache, in a fresh
    git repository at `target`: what a clone with the venv installed holds."""
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"],
                            cwd=PROJECT_ROOT, capture_output=True, check=True).stdout
    for name in filter(None, listed.decode().split("\0")):
        source = PROJECT_ROOT / name
        if source.is_file():
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target / name)
    if MOTION_CACHE.is_dir():
        shutil.copytree(MOTION_CACHE, target / MOTION_CACHE.relative_to(PROJECT_ROOT))
    commit_all(target)
    return target


def commit_all(repo: Path) -> None:
    """`git init` (if needed) and commit everything in `repo`."""
    git = ["git", "-c", "user.name=bench", "-c", "user.email=bench@localhost"]
    for command in (["init", "-q"], ["add", "-A"], ["commit", "-qm", "bench"]):
        subprocess.run([*git, *command], cwd=repo, check=True, capture_output=True)


def noop_pipeline(target: Path, stages: int) -> Path:
    """A DVC repository of `stages` chained stages that do nothing but write their output."""
    target.mkdir(parents=True)
    subprocess.run(["git", "init", "-q"], cwd=target, check=True)
    subprocess.run([str(Path(sys.executable).parent / "dvc"), "init", "-q"], cwd=target,
                   check=True)
    chain = {f"s{i}": {"cmd": f"echo {i} > s{i}.txt", "deps": [f"s{i - 1}.txt"] if i else [],
                       "outs": [f"s{i}.txt"]} for i in range(stages)}
    (target / "dvc.yaml").write_text(yaml.safe_dump({"stages": chain}, sort_keys=False))
    commit_all(target)
    return target


def bench_dvc(work: Path) -> dict:
    """`dvc repro -f` of the default pipeline in a copy of the project, against DVC's own cost:
    `dvc repro -f` of as many no-op stages, one after the other, each after a first
    `dvc repro` of its repository (the store, DVC's state)."""
    env = user_env()
    dvc = str(Path(sys.executable).parent / "dvc")
    stages = len(JOB_STEPS) + len(TRIAL_STEPS) * UNROLLED_TRIALS + 1  # and the report
    repos = {"repro": copy_project(work / "dvc-project"),
             "floor": noop_pipeline(work / "dvc-floor", stages)}
    for repo in repos.values():
        run_command([dvc, "repro"], env, repo)
    seconds = {name: run_command([dvc, "repro", "-f"], env, repo)[0]
               for name, repo in repos.items()}
    return {"dvc_repro_s": seconds["repro"], "dvc_floor_s": seconds["floor"],
            "dvc_stages": stages}
