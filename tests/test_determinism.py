"""Determinism: one config and seed give identical summary.json numbers on every path.

Four real paths: in-process (`pipeline.steps.run_trials`), the CLI serial
(`python -m pipeline.run`), the CLI in parallel (joblib launcher, two workers) and DVC
(`dvc repro` in a fresh copy of the project). The three processes start together when the
module's first test runs and work while the in-process reference is computed; each test then
waits for its own. Thread counts differ on purpose: BLAS/OpenMP use 4 threads in the serial CLI
run, 1 in the parallel workers and the library default in process and under DVC.
Everything in summary.json is compared except `runs.NOT_COMPARED` (the tracking settings).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from runs import Run, numbers, processes, read_summary, sweep_summaries

from pipeline.bench.dvc import copy_project
from pipeline.config import compose
from pipeline.dvc_params import write_params

SEED = 1  # succeeds on trial 2: imitation, then a plan on the learned model; cheap under DVC
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")

pytestmark = pytest.mark.slow


def threads(n: int) -> dict[str, str]:
    """Environment variables fixing the BLAS and OpenMP thread counts to n."""
    return {name: str(n) for name in THREAD_VARIABLES}


@pytest.fixture(scope="module")
def started(tmp_path_factory) -> Iterator[tuple[Path, dict[str, Run]]]:
    """The CLI serial, CLI parallel and DVC runs, started together; killed if left running."""
    root = tmp_path_factory.mktemp("determinism")
    copy = copy_project(root / "project")  # the bench's: the files, the motion cache
    write_params(copy / "params.yaml", [f"seed={SEED}"])  # what `dvc exp run -S` writes
    bin_dir = str(Path(sys.executable).parent)
    dvc_env = {"PATH": bin_dir + os.pathsep + os.environ["PATH"], "DVC_NO_ANALYTICS": "1"}
    with processes(root / "logs") as group:
        runs = {
            "dvc": group.start("dvc", [str(Path(bin_dir) / "dvc"), "repro", "--quiet"],
                               cwd=copy, env=dvc_env),
            "serial": group.app("serial", [
                f"seed={SEED}", f"tracking.uri=sqlite:///{root}/mlflow.db",
                f"hydra.run.dir={root}/serial",
            ], env=threads(4)),
            "parallel": group.app("parallel", [
                "-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", f"seed=0,{SEED}",
                "tracking=off", f"hydra.sweep.dir={root}/parallel",
            ], env=threads(1)),
        }
        yield root, runs


@pytest.fixture(scope="module")
def reference(started, tmp_path_factory) -> dict:
    """summary.json of the in-process run of the default config with SEED (others run meanwhile)."""
    from pipeline.steps.loop import run_trials

    folder = tmp_path_factory.mktemp("in_process")
    run_trials(compose([f"seed={SEED}"]), folder)
    return read_summary(folder)


def test_not_compared_entries_are_only_the_tracking_settings(reference):
    """The comparison drops the tracking settings and their digest, and nothing else."""
    kept = numbers(reference)
    assert set(reference) - set(kept) == {"config_digest"}
    assert set(reference["config"]) - set(kept["config"]) == {"tracking"}
    assert kept["trials"] == reference["trials"] and len(kept["trials"]) == 2


def test_cli_serial_run_matches_in_process(started, reference):
    """`python -m pipeline.run` (tracking on, 4 BLAS threads) gives the in-process numbers."""
    root, runs = started
    runs["serial"].finish()
    assert numbers(read_summary(root / "serial")) == numbers(reference)


def test_cli_parallel_runs_match_in_process(started, reference, job):
    """Two joblib workers (1 BLAS thread each) give the in-process numbers of both seeds."""
    root, runs = started
    runs["parallel"].finish()
    by_seed = sweep_summaries(root / "parallel")
    assert sorted(by_seed) == [0, SEED]
    seed0 = read_summary(job[0])  # conftest: the in-process run of seed 0, tracking off
    assert numbers(by_seed[0]) == numbers(seed0)
    assert numbers(by_seed[SEED]) == numbers(reference)
    assert by_seed[0]["trials"] != by_seed[SEED]["trials"]  # the seed reaches each worker


def test_dvc_repro_matches_in_process(started, reference):
    """`dvc repro` of the unrolled stages, one process per stage, gives the in-process numbers."""
    root, runs = started
    runs["dvc"].finish()
    outputs = root / "project" / "outputs"
    assert numbers(read_summary(outputs)) == numbers(reference)
    assert (outputs / "mlflow.db").exists()  # the report stage ran with tracking on
    report = (outputs / "report" / "report.md").read_text()  # the same report as a sweep's
    trials = reference["trials_to_success"]
    assert f"| 1 | {int(trials is not None)} | {trials or '–'} |" in report
    assert (outputs / "report" / "figure5_0.png").exists()


def test_bytecode_in_stage_folders_leaves_the_dvc_pipeline_up_to_date(started):
    """Python's __pycache__ in dependency folders does not count (.dvcignore): still up to date."""
    root, runs = started
    runs["dvc"].finish()
    copy = root / "project"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    subprocess.run([sys.executable, "-c", "import stages.fit, stages.plan, stages.execute"],
                   cwd=copy, env=env, check=True)
    assert list(copy.glob("stages/*/__pycache__/*.pyc"))
    dvc = str(Path(sys.executable).parent / "dvc")
    status = subprocess.run([dvc, "status", "--quiet"], cwd=copy, capture_output=True,
                            text=True, env={**env, "DVC_NO_ANALYTICS": "1"})
    assert status.returncode == 0, status.stdout + status.stderr


def test_a_second_dvc_repro_is_up_to_date_and_a_forced_report_keeps_dvc_lock(started):
    """`make repro` twice: nothing to run the second time; the report stage run again writes
    the same outputs (no date, commit or recording among them), so dvc.lock stays as it was."""
    root, runs = started
    runs["dvc"].finish()
    copy = root / "project"
    dvc = str(Path(sys.executable).parent / "dvc")
    env = {**os.environ, "PATH": str(Path(sys.executable).parent) + os.pathsep
           + os.environ["PATH"], "DVC_NO_ANALYTICS": "1"}
    lock = (copy / "dvc.lock").read_bytes()
    again = subprocess.run([dvc, "repro"], cwd=copy, capture_output=True, text=True, env=env)
    assert again.returncode == 0, again.stdout + again.stderr
    assert "Data and pipelines are up to date" in again.stdout, again.stdout
    forced = subprocess.run([dvc, "repro", "--force", "--single-item", "report"], cwd=copy,
                            capture_output=True, text=True, env=env)
    assert forced.returncode == 0, forced.stdout + forced.stderr
    assert (copy / "dvc.lock").read_bytes() == lock
    assert "Written" not in (copy / "outputs" / "report" / "report.md").read_text()


def test_a_change_to_the_planner_re_runs_only_the_stages_that_import_it(started):
    """After `dvc repro`, touching stages/plan/solver.py leaves demonstrate, ingest and fit@1
    up to date in `dvc status` and changes plan@1 (and evaluate@1: adjust=auto replans);
    putting it back leaves everything up to date again."""
    root, runs = started
    runs["dvc"].finish()
    copy = root / "project"
    solver = copy / "stages" / "plan" / "solver.py"
    original = solver.read_text()
    dvc = str(Path(sys.executable).parent / "dvc")
    env = {**os.environ, "DVC_NO_ANALYTICS": "1"}

    def changed() -> set[str]:
        """The stages `dvc status` finds changed, by name (a trial stage's without its file,
        `outputs/trials/1/plan/dvc.yaml:plan@1`)."""
        done = subprocess.run([dvc, "status", "--json"], cwd=copy, capture_output=True,
                              text=True, env=env, check=True)
        return {name.rpartition(":")[2] for name in json.loads(done.stdout)}

    try:
        solver.write_text(original + "# touched\n")
        touched = changed()
    finally:
        solver.write_text(original)
    assert not touched & {"demonstrate", "ingest", "fit@1", "execute@1"}
    assert {"plan@1", "plan@8", "evaluate@1", "report"} <= touched
    assert changed() == set()
