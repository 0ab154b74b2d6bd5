"""Staging folders (`pipeline.atomic.replaced_folder`): one a `kill -9` left behind is removed by
the next folder staged beside it and by `make clean`; one a live process holds is kept.

The stale state is reached as a kill leaves it, with no race: a process stages a folder, says
so on stdout and waits on its stdin; the test kills it with SIGKILL and waits for its end.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

from pipeline import atomic
from pipeline.project import PROJECT_ROOT

HOLD = """\
import sys
from pathlib import Path
from pipeline import atomic
with atomic.replaced_folder(Path(sys.argv[1])) as staging:
    (staging / "part").write_text("staged")
    print(staging, flush=True)
    sys.stdin.read()
"""


def _holding(folder: Path) -> tuple[subprocess.Popen, Path]:
    """A process that stages `folder` and waits; the staging folder, once it exists."""
    proc = subprocess.Popen([sys.executable, "-c", HOLD, str(folder)], cwd=PROJECT_ROOT,
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(PROJECT_ROOT)})
    staging = Path(proc.stdout.readline().strip())
    assert staging.name.startswith(f".{folder.name}.staging."), staging
    return proc, staging


def _killed(folder: Path) -> Path:
    """The staging folder of `folder` as a `kill -9` of its process leaves it."""
    proc, staging = _holding(folder)
    proc.send_signal(signal.SIGKILL)
    assert proc.wait(timeout=60) == -signal.SIGKILL
    proc.stdout.close()
    proc.stdin.close()
    assert (staging / "part").exists()
    return staging


def test_a_killed_runs_staging_folder_goes_with_the_next_run_a_live_ones_stays(tmp_path):
    sweep = tmp_path / "sweep"
    stale = _killed(sweep / "0_seed=0")
    live_proc, live = _holding(sweep / "1_seed=1")
    try:
        with atomic.replaced_folder(sweep / "2_seed=2") as staging:
            assert not stale.exists() and live.exists()
            (staging / "summary.json").write_text("{}")
        assert (sweep / "2_seed=2" / "summary.json").exists()
    finally:
        live_proc.communicate(timeout=60)  # closes its stdin: it moves its folder into place
    assert (sweep / "1_seed=1" / "part").read_text() == "staged"
    assert sorted(p.name for p in sweep.iterdir()) == ["1_seed=1", "2_seed=2"]


def test_remove_stale_staging_keeps_a_folder_held_in_this_process(tmp_path):
    """A lock is an open file's: the folder this process is staging is held against itself."""
    with atomic.replaced_folder(tmp_path / "job") as staging:
        assert atomic.remove_stale_staging(tmp_path) == [] and staging.exists()
    stale = _killed(tmp_path / "other")
    assert atomic.remove_stale_staging(tmp_path) == [stale]


def _git(repo: Path, *args: str) -> None:
    subprocess.run(["git", *args], cwd=repo, check=True, capture_output=True)


def test_make_clean_removes_stale_staging_folders_and_keeps_committed_outputs(tmp_path):
    """Wherever under outputs/ a staging folder lies, committed step folders' too."""
    repo = tmp_path / "clone"
    repo.mkdir()
    for name in ("Makefile", ".gitignore"):
        shutil.copy(PROJECT_ROOT / name, repo / name)
    metrics = repo / "outputs" / "metrics.json"
    step = repo / "outputs" / "trials" / "1" / "fit" / "dvc.yaml"
    for kept in (metrics, step):
        kept.parent.mkdir(parents=True, exist_ok=True)
        kept.write_text("{}\n")
    _git(repo, "init", "-q")
    _git(repo, "add", "-A")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "outputs")
    stale = [_killed(repo / "outputs" / where) for where in
             ("multirun/2026-12-22_10-00-00/0_seed=0", "runs/2026-12-22_10-00-00", "report",
              "trials/1/fit", "plots")]
    (stale[3] / "dvc.yaml").write_text("{}\n")  # the path of a committed file: not ignored
    done = subprocess.run(["make", "clean"], cwd=repo, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert not [p for p in stale if p.exists()]
    assert metrics.exists() and step.exists()
