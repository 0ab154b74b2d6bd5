"""Scale-out by config: the Slurm and Ray launcher options compose, and their jobs really run.

The launchers are optional extras (`.[slurm]`, part of `.[dev]`, so CI runs those tests; and
`.[ray]`). A test needing an extra is skipped, saying so, only when the extra is not installed.
Slurm itself cannot run here: its jobs are checked through submitit's local executor, which
drives the same launcher code (job pickling, job arrays, results) with processes on this machine.
"""

from __future__ import annotations

import importlib.util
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
from runs import numbers, processes, read_summary, sweep_summaries

from pipeline.config import compose
from pipeline.project import PROJECT_ROOT
from pipeline.run import preflight

CONF = str(PROJECT_ROOT / "conf")
SUBMITIT = "hydra_plugins.hydra_submitit_launcher"
RAY = "hydra_plugins.hydra_ray_launcher"


def needs(plugin: str, extra: str) -> pytest.MarkDecorator:
    """Skip unless the launcher plugin of an optional extra is installed."""
    absent = importlib.util.find_spec(plugin) is None
    return pytest.mark.skipif(absent, reason=f"optional extra not installed: "
                                             f"pip install -e '.[{extra}]'")


needs_slurm = needs(SUBMITIT, "slurm")
needs_ray = needs(RAY, "ray")

LAUNCHER_OVERRIDES = [
    "hydra/launcher=submitit_slurm", "hydra.launcher.partition=cpu",
    "hydra.launcher.timeout_min=5", "+hydra.launcher.additional_parameters.mail-type=END",
    "hydra/launcher=ray", "+hydra.launcher.ray.init.num_cpus=2",
]


def test_preflight_leaves_launcher_overrides_to_hydra():
    """Launcher choices and settings pass the pre-Hydra check, which still checks the rest."""
    preflight(["-m", *LAUNCHER_OVERRIDES, "seed=0,1"])
    with pytest.raises(SystemExit) as stopped:
        preflight(["-m", *LAUNCHER_OVERRIDES, "seed=0,1", "trials.max=0"])
    assert stopped.value.code == 2


@pytest.mark.parametrize("option, target, expected", [
    pytest.param("slurm", "submitit_launcher.SlurmLauncher",
                 {"partition": None, "cpus_per_task": 1, "mem_gb": 2, "timeout_min": 30,
                  "array_parallelism": 64}, marks=needs_slurm),
    pytest.param("submitit_slurm", "submitit_launcher.SlurmLauncher", {"timeout_min": 60},
                 marks=needs_slurm),
    pytest.param("submitit_local", "submitit_launcher.LocalLauncher", {}, marks=needs_slurm),
    pytest.param("ray", "ray_launcher.RayLauncher", {"ray": {"init": {"address": None},
                                                             "remote": {}}}, marks=needs_ray),
    pytest.param("ray_cluster", "ray_launcher.RayLauncher",
                 {"ray": {"init": {"address": "auto", "object_store_memory": None},
                          "remote": {"num_cpus": 1}}}, marks=needs_ray),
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
    from pipeline.steps.sequence import run_trials

    done: dict[int, dict] = {}

    def summary(seed: int) -> dict:
        """summary.json of the in-process run of `seed`."""
        if seed not in done:
            folder = tmp_path_factory.mktemp(f"seed{seed}")
            run_trials(compose([f"seed={seed}", f"trials.max={TRIALS}", "tracking=off"]), folder)
            done[seed] = read_summary(folder)
        return done[seed]

    return summary


@pytest.fixture
def ray_temp_dir() -> Iterator[Path]:
    """A short private folder for a local Ray instance (its socket paths must stay short)."""
    folder = Path(tempfile.mkdtemp(prefix="ray-"))
    yield folder
    shutil.rmtree(folder, ignore_errors=True)


@pytest.mark.slow
@pytest.mark.parametrize("launcher", [
    pytest.param("submitit_local", marks=needs_slurm),
    pytest.param("ray", marks=needs_ray),
])
def test_launcher_runs_two_jobs_with_the_in_process_numbers(launcher, in_process, tmp_path,
                                                            request):
    """Two jobs through a real launcher finish, and each equals the in-process run of its seed.

    Ray: a local instance (2 CPUs, no dashboard, its files and login token in temporary
    folders) that the app starts and stops.
    """
    extra, env = [], {}
    if launcher == "ray":
        temp = request.getfixturevalue("ray_temp_dir")
        extra = ["+hydra.launcher.ray.init.num_cpus=2",
                 "+hydra.launcher.ray.init.include_dashboard=false",
                 f"+hydra.launcher.ray.init._temp_dir={temp}"]
        env = {"HOME": str(temp), "RAY_ADDRESS": "", "RAY_USAGE_STATS_ENABLED": "0"}
    with processes(tmp_path / "logs") as group:
        run = group.app(launcher, [
            "-m", f"hydra/launcher={launcher}", *extra, "seed=0,1", f"trials.max={TRIALS}",
            "tracking=off", f"hydra.sweep.dir={tmp_path}/sweep",
        ], env=env)
        expected = {seed: numbers(in_process(seed)) for seed in (0, 1)}  # meanwhile
        run.finish()
    by_seed = sweep_summaries(tmp_path / "sweep")
    assert {seed: numbers(s) for seed, s in by_seed.items()} == expected
    for folder in (tmp_path / "sweep").glob("*/summary.json"):
        assert (folder.parent / "figures" / "learning.png").exists()
