"""Scale-out by config: the Slurm launcher options compose, and their jobs really run.

The launcher is the optional extra `.[slurm]` (part of `.[dev]`, so CI runs these tests); a test
needing it is skipped, saying so, only when it is not installed. Jobs really run twice: through
submitit's local executor (the launcher's code with local processes, numbers checked against
in-process runs), and as a sweep through a real single-node Slurm cluster that the test set-up
installs if missing and starts (`.ci/slurm-cluster`), logging to a real MLflow server.
The Ray launcher is not supported: choosing it stops with one line naming the launchers.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import yaml
from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.utils import instantiate
from mlflow_runs import check_job_runs, parent_runs
from runs import numbers, processes, read_summary, sweep_summaries

from pipeline.config import compose
from pipeline.project import PROJECT_ROOT
from pipeline.run import preflight

CONF = str(PROJECT_ROOT / "conf")
SUBMITIT = "hydra_plugins.hydra_submitit_launcher"
CLUSTER = PROJECT_ROOT / ".ci" / "slurm-cluster"
CANNOT = 3  # .ci/slurm-cluster's exit status when this machine cannot run a cluster

# The tracking tests' real MLflow server (a module-scoped fixture: one server for this module).


def needs(plugin: str, extra: str) -> pytest.MarkDecorator:
    """Skip unless the launcher plugin of an optional extra is installed."""
    absent = importlib.util.find_spec(plugin) is None
    return pytest.mark.skipif(absent, reason=f"optional extra not installed: "
                                             f"pip install -e '.[{extra}]'")


needs_slurm = needs(SUBMITIT, "slurm")

LAUNCHER_OVERRIDES = [
    "hydra/launcher=submitit_slurm", "hydra.launcher.partition=cpu",
    "hydra.launcher.timeout_min=5", "+hydra.launcher.additional_parameters.mail-type=END",
]


def test_preflight_passes_launcher_overrides_and_checks_the_rest():
    """Launcher choices that exist, and launcher settings, pass the pre-Hydra check, which
    still checks the experiment's overrides."""
    preflight(["-m", *LAUNCHER_OVERRIDES, "seed=0,1"])
    with pytest.raises(SystemExit) as stopped:
        preflight(["-m", *LAUNCHER_OVERRIDES, "seed=0,1", "trials.max=0"])
    assert stopped.value.code == 2


@pytest.mark.parametrize("choice", ["hydra/launcher=ray", "hydra/launcher=slurm,ray_cluster",
                                    "+hydra/launcher=ray"])
def test_a_launcher_that_does_not_exist_stops_with_one_line(choice, tmp_path):
    """Ray's launcher is not supported: choosing it (or any launcher not in conf/ or Hydra's
    plugins) is one line naming hydra/launcher and the launchers there are, exit status 2,
    before any folder is created."""
    result = subprocess.run(
        [sys.executable, "-m", "pipeline.run", "-m", choice, "seed=0,1",
         f"hydra.sweep.dir={tmp_path}/sweep"],
        capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=120,
    )
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    assert "hydra/launcher has no option 'ray" in lines[0], lines[0]
    assert lines[0].endswith("the options are basic, cores, joblib, slurm, submitit_local, "
                             "submitit_slurm"), lines[0]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("option, target, expected", [
    pytest.param("slurm", "submitit_launcher.SlurmLauncher",
                 {"partition": None, "cpus_per_task": 1, "mem_gb": 2, "timeout_min": 30,
                  "array_parallelism": 64}, marks=needs_slurm),
    pytest.param("submitit_slurm", "submitit_launcher.SlurmLauncher", {"timeout_min": 60},
                 marks=needs_slurm),
    pytest.param("submitit_local", "submitit_launcher.LocalLauncher", {}, marks=needs_slurm),
])
def test_launcher_option_composes_and_instantiates(option, target, expected):
    """`hydra/launcher=OPTION` composes with conf/ and builds the plugin's launcher."""
    from omegaconf import OmegaConf

    with initialize_config_dir(CONF, version_base="1.3"):
        cfg = hydra_compose("config", overrides=[f"hydra/launcher={option}"],
                            return_hydra_config=True)
        launcher_cfg = cfg.hydra.launcher
        assert launcher_cfg._target_.endswith(target)
        values = OmegaConf.to_container(launcher_cfg, resolve=True)
        assert {key: values[key] for key in expected} == expected
        launcher = instantiate(launcher_cfg)
    assert type(launcher).__name__ == target.rsplit(".", 1)[1]
    assert cfg.seed == 0 and cfg.trials.max == 8  # the experiment itself is untouched


@pytest.mark.parametrize("sweep", ["paper", "mismatch"])
@pytest.mark.parametrize("launcher, expected", [
    pytest.param([], {"n_jobs": -1}, id="its-own"),
    pytest.param(["hydra/launcher=slurm", "hydra.launcher.partition=cpu"],
                 {"partition": "cpu", "cpus_per_task": 1}, id="slurm", marks=needs_slurm),
])
def test_a_paper_sweep_takes_a_launcher_from_the_command_line(sweep, launcher, expected):
    """`+sweep=NAME` runs on joblib with a worker per core unless a launcher is chosen; a chosen
    one replaces it whole (no joblib setting is left over to break the Slurm launcher's)."""
    with initialize_config_dir(CONF, version_base="1.3"):
        cfg = hydra_compose("config", overrides=[f"+sweep={sweep}", *launcher],
                            return_hydra_config=True)
    values = {key: cfg.hydra.launcher[key] for key in expected}
    assert values == expected
    assert ("n_jobs" in cfg.hydra.launcher) == (not launcher)


@needs_slurm
def test_cli_accepts_a_launcher_option_and_its_settings():
    """The app, preflight included, takes `hydra/launcher=slurm` and `hydra.launcher.*`."""
    result = subprocess.run(
        [sys.executable, "-m", "pipeline.run", "hydra/launcher=slurm",
         "hydra.launcher.partition=cpu", "hydra.launcher.mem_gb=4", "seed=3",
         "--cfg", "hydra", "-p", "hydra.launcher"],
        capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=120,
    )
    assert result.returncode == 0, result.stderr
    launcher = yaml.safe_load(result.stdout)
    assert launcher["partition"] == "cpu" and launcher["mem_gb"] == 4
    assert launcher["_target_"].endswith("SlurmLauncher")


TRIALS = 1  # the imitation trial: each job is short, and still writes its whole job folder


@pytest.fixture(scope="module")
def in_process(tmp_path_factory) -> Callable[[int], dict]:
    """summary.json of the in-process run of a seed (trials.max = TRIALS, tracking off), once."""
    from pipeline.steps.loop import run_trials

    done: dict[int, dict] = {}

    def summary(seed: int) -> dict:
        """summary.json of the in-process run of `seed`."""
        if seed not in done:
            folder = tmp_path_factory.mktemp(f"seed{seed}")
            run_trials(compose([f"seed={seed}", f"trials.max={TRIALS}", "tracking=off"]), folder)
            done[seed] = read_summary(folder)
        return done[seed]

    return summary


@pytest.mark.slow
@needs_slurm
def test_local_launcher_runs_two_jobs_with_the_in_process_numbers(in_process, tmp_path):
    """Two jobs through submitit's local executor (the Slurm launcher's code: pickled jobs, job
    arrays, results; local processes) finish, and each equals the in-process run of its seed."""
    with processes(tmp_path / "logs") as group:
        run = group.app("submitit_local", [
            "-m", "hydra/launcher=submitit_local", "seed=0,1", f"trials.max={TRIALS}",
            "tracking=off", f"hydra.sweep.dir={tmp_path}/sweep",
        ])
        expected = {seed: numbers(in_process(seed)) for seed in (0, 1)}  # meanwhile
        run.finish()
    by_seed = sweep_summaries(tmp_path / "sweep")
    assert {seed: numbers(s) for seed, s in by_seed.items()} == expected
    for folder in (tmp_path / "sweep").glob("*/summary.json"):
        assert (folder.parent / "figures" / "learning.png").exists()


# ---------------------------------------------------------------------------------------------
# A real Slurm cluster


@pytest.fixture(scope="module")
def slurm_cluster() -> Iterator[dict[str, str]]:
    """A real single-node Slurm cluster on this machine (`.ci/slurm-cluster`: installed with
    apt-get if missing, started, its node idle), stopped afterwards; the environment its
    clients need. Skips, with the script's line, where this machine cannot run one."""
    folder = Path(tempfile.mkdtemp(prefix="slurm-"))  # short: munge's socket path is limited
    command = [sys.executable, str(CLUSTER)]
    try:
        started = subprocess.run([*command, "start", str(folder)], capture_output=True,
                                 text=True, timeout=900)
        if started.returncode == CANNOT:
            pytest.skip(started.stderr.strip())
        assert started.returncode == 0, started.stderr
        yield {"SLURM_CONF": str(folder / "slurm.conf")}
    finally:
        subprocess.run([*command, "stop", str(folder)], timeout=120)
        shutil.rmtree(folder, ignore_errors=True)


def slurm_jobs(env: dict[str, str], array_id: str) -> dict[str, str]:
    """The tasks of a job array as slurmctld records them (it keeps ended jobs for
    MinJobAge, 300 s by default): the JobState of each task, by `ARRAYID_TASK`."""
    shown = subprocess.run(["scontrol", "-o", "show", "job", array_id], capture_output=True,
                           text=True, check=True, env={**os.environ, **env}).stdout
    fields = [dict(f.split("=", 1) for f in line.split() if "=" in f)
              for line in shown.splitlines()]
    return {f"{f['ArrayJobId']}_{f['ArrayTaskId']}": f["JobState"] for f in fields}


SLURM_SEEDS = [0, 1, 2, 3]
SLURM_TRIALS = 2  # two nested trial runs per job; a job is a few seconds


@pytest.mark.slow
@needs_slurm
def test_slurm_sweep_on_a_real_cluster_loses_nothing(slurm_cluster, mlflow_server, tmp_path):
    """A 4-job sweep through `hydra/launcher=slurm` on a real cluster, logging to a real MLflow
    server: each job ran as a task of one Slurm job array that ended COMPLETED, wrote its job
    folder, and has one FINISHED parent run on the server with all its trial runs, metrics and
    artifacts."""
    uri, _ = mlflow_server
    sweep = tmp_path / "sweep"
    with processes(tmp_path / "logs") as group:
        run = group.app("slurm", [
            "-m", "hydra/launcher=slurm", "hydra.launcher.partition=cpu",
            f"seed={','.join(map(str, SLURM_SEEDS))}", f"trials.max={SLURM_TRIALS}",
            "tracking=server", f"tracking.uri={uri}", "tracking.experiment=slurm",
            f"hydra.sweep.dir={sweep}",
        ], env=slurm_cluster)
        run.finish(timeout_s=600)
    summaries = sweep_summaries(sweep)
    assert sorted(summaries) == SLURM_SEEDS
    for summary in summaries.values():
        check_job_runs(uri, "slurm", summary)
    assert len(parent_runs(uri, "slurm")) == len(SLURM_SEEDS)
    # Submitit's folders: the array's sbatch script (ARRAYID/) and one per task (ARRAYID_TASK/,
    # the ids slurmctld gave), each holding the task's log and result.
    submitit = sweep / ".submitit"
    tasks = sorted(p.name for p in submitit.iterdir()
                   if p.is_dir() and re.fullmatch(r"\d+_\d+", p.name))
    array_ids = {t.split("_")[0] for t in tasks}
    assert len(tasks) == len(SLURM_SEEDS) and len(array_ids) == 1, tasks
    array_id = array_ids.pop()
    script = (submitit / array_id / f"{array_id}_submission.sh").read_text()
    assert "#SBATCH --partition=cpu" in script and "#SBATCH --array=0-3%" in script, script
    assert slurm_jobs(slurm_cluster, array_id) == dict.fromkeys(tasks, "COMPLETED")
    for task in tasks:
        assert (submitit / task / f"{task}_0_result.pkl").exists()
