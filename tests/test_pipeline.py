"""End to end: the Hydra app, the DVC parameters and clean errors (determinism:
test_determinism.py)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from hydra import compose as hydra_compose
from hydra import initialize_config_dir

from pipeline.config import compose, validate
from pipeline.dvc_params import composed_params
from pipeline.job import run_job
from pipeline.project import PROJECT_ROOT

CONF = str(PROJECT_ROOT / "conf")


def test_params_yaml_is_the_composed_conf():
    """params.yaml (what DVC stages read) equals a fresh compose of conf/."""
    committed = yaml.safe_load((PROJECT_ROOT / "params.yaml").read_text())
    assert committed == composed_params()


def test_hydra_initialize_composes_every_group_option():
    """Tests compose configs the lightning-hydra-template way; each shipped option validates."""
    with initialize_config_dir(CONF, version_base="1.3"):
        for override in ("adjust=none", "adjust=delta_theta", "adjust=c",
                         "adjust=terminal_velocity", "adjust=auto", "tracking=off",
                         "tracking=server", "model=parametric", "model=nonparametric",
                         "demo=one_pump", "demo=two_pump", "robot=default", "robot=drag",
                         "robot=saturating"):
            config = validate(hydra_compose("config", overrides=[override]))
            assert config.trials.max == 8


def _run(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    """Run the Hydra app in a subprocess with outputs under `cwd`."""
    return subprocess.run(
        [sys.executable, "-m", "pipeline.run", f"hydra.run.dir={cwd}/job", *args],
        capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=600,
    )


@pytest.mark.parametrize("override, field", [
    ("trials.max=0", "trials.max"),
    ("robot.pendulum.rod_length_m=-0.3", "robot.pendulum.rod_length_m"),
    ("robot.physics_hz=0", "robot.physics_hz"),
    ("smoothing.swing=0", "smoothing.swing"),
    ("model=nosuch", "model has no option 'nosuch'"),
    ("+nosuch=1", "nosuch"),
])
def test_impossible_config_value_is_one_line_exit_2(tmp_path, override, field):
    """A bad value stops before anything runs: one line naming the field, status 2, no job."""
    result = _run([override], tmp_path)
    assert result.returncode == 2, result.stderr
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and field in lines[0] and "Traceback" not in result.stderr
    assert not (tmp_path / "job").exists()


def test_bad_value_inside_a_sweep_stops_the_whole_multirun(tmp_path):
    """Every value of a sweep is checked before Hydra starts any job."""
    result = subprocess.run(
        [sys.executable, "-m", "pipeline.run", "-m", f"hydra.sweep.dir={tmp_path}/sweep",
         "seed=0,1", "trials.max=3,0"],
        capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=600,
    )
    assert result.returncode == 2
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "trials.max" in lines[0]
    assert not (tmp_path / "sweep").exists()


def test_malformed_demo_file_is_one_line_exit_2(tmp_path):
    """A user's broken demonstration names the file, exits 2, leaves no job output."""
    bad = tmp_path / "demo.csv"
    bad.write_text("t,theta\n0,1\n")
    result = _run([f"demo.path={bad}", "tracking=off"], tmp_path)
    assert result.returncode == 2
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and str(bad) in lines[0] and "x" in lines[0]
    assert not (tmp_path / "job").exists()


@pytest.mark.slow
def test_default_job_end_to_end_with_tracking(tmp_path):
    """The default configuration end to end: learns, writes summary, figures, .rrd, MLflow."""
    from mlflow.tracking import MlflowClient

    uri = f"sqlite:///{tmp_path}/mlflow.db"
    config = compose(["seed=0", f"tracking.uri={uri}", "tracking.experiment=e2e"])
    summary = run_job(config, tmp_path / "job")
    job = tmp_path / "job"
    on_disk = json.loads((job / "summary.json").read_text())
    assert on_disk["trials_to_success"] == summary["trials_to_success"]
    trials = on_disk["trials"]
    # The paper's lessons: imitation fails and does not get halfway up; planning succeeds fast.
    assert trials[0]["kind"] == "imitation" and not trials[0]["success"]
    assert trials[0]["max_height"] < 0.5
    assert on_disk["success"]
    assert 0.0 < trials[1]["alpha1"] < 0.02 and 0.5 < trials[1]["alpha2"] < 0.6
    for key in ("trial", "kind", "success", "outcome", "max_height", "alpha1", "alpha2",
                "delta_theta", "c", "cost"):
        assert key in trials[-1]
    assert (job / "figures" / "learning.png").stat().st_size > 10_000
    assert (job / "swingup.rrd").stat().st_size > 10_000
    for t in trials:
        assert (job / "trials" / str(t["trial"]) / "trial.png").exists()
    client = MlflowClient(tracking_uri=uri)
    experiment = client.get_experiment_by_name("e2e")
    parents = client.search_runs([experiment.experiment_id],
                                 "tags.model = 'parametric'")
    parents = [r for r in parents if "mlflow.parentRunId" not in r.data.tags]
    assert len(parents) == 1
    children = client.search_runs(
        [experiment.experiment_id], f"tags.mlflow.parentRunId = '{parents[0].info.run_id}'"
    )
    assert len(children) == len(trials)
    assert {c.data.tags["outcome"] for c in children} == {t["outcome"] for t in trials}
    assert all("max_height" in c.data.metrics for c in children)


@pytest.mark.slow
def test_parametric_planner_succeeds_by_trial_3_for_most_seeds(tmp_path):
    """The paper's §6.1 on seeds 0-4: imitation fails below halfway, planning succeeds by 3."""
    from pipeline.steps.loop import run_trials

    results = [run_trials(compose([f"seed={seed}", "tracking=off"]), tmp_path / str(seed))
               for seed in range(5)]
    by_three = [r["trials_to_success"] is not None and r["trials_to_success"] <= 3
                for r in results]
    assert sum(by_three) >= 3, [r["trials_to_success"] for r in results]
    assert all(r["trials"][0]["max_height"] < 0.5 for r in results)
    for r in results:  # a1, a2 near the paper's (a1 0.0056-0.0094, a2 0.55-0.57)
        for t in r["trials"][1:]:
            assert 0.0 < t["alpha1"] < 0.015 and 0.53 < t["alpha2"] < 0.60


@pytest.mark.slow
def test_model_by_adjust_sweep_runs_in_parallel_and_is_tracked(tmp_path):
    """Issue 3's sweep: model x adjust on 2 joblib workers, each job a run with nested trials,
    its summary carrying the nonparametric model's bandwidths and the task parameters."""
    from mlflow.tracking import MlflowClient

    uri = f"sqlite:///{tmp_path}/mlflow.db"
    result = subprocess.run(
        [sys.executable, "-m", "pipeline.run", "-m", "model=parametric,nonparametric",
         "adjust=delta_theta,c", "trials.max=2", "hydra/launcher=joblib",
         "hydra.launcher.n_jobs=2", f"hydra.sweep.dir={tmp_path}/sweep",
         f"tracking.uri={uri}", "tracking.experiment=sweep"],
        capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=900,
    )
    assert result.returncode == 0, result.stderr
    summaries = [json.loads(p.read_text()) for p in (tmp_path / "sweep").glob("*/summary.json")]
    choices = {(s["config"]["model"]["kind"], s["config"]["adjust"]["strategy"])
               for s in summaries}
    assert choices == {(m, a) for m in ("parametric", "nonparametric")
                       for a in ("delta_theta", "c")}
    for summary in summaries:
        planned = summary["trials"][1]
        assert planned["kind"] == "planned" and "c" in planned and "delta_theta" in planned
        if summary["config"]["model"]["kind"] == "nonparametric":
            assert planned["alpha1"] is None and planned["cv_bandwidth_theta"] > 0
            assert planned["bandwidth_theta"] == pytest.approx(2 * planned["cv_bandwidth_theta"])
        else:
            assert "cv_bandwidth_theta" not in planned and planned["alpha2"] > 0.5
    assert len(list((tmp_path / "sweep").glob("*/swingup.rrd"))) == 4
    client = MlflowClient(tracking_uri=uri)
    experiment = client.get_experiment_by_name("sweep")
    runs = client.search_runs([experiment.experiment_id])
    parents = [r for r in runs if "mlflow.parentRunId" not in r.data.tags]
    assert {(r.data.tags["model"], r.data.tags["adjust"]) for r in parents} == choices
    assert len(runs) - len(parents) == 8  # two nested trial runs per job
    nonparametric = [r for r in parents if r.data.tags["model"] == "nonparametric"]
    assert all("cv_bandwidth_theta" in r.data.metrics for r in nonparametric)


@pytest.mark.slow
def test_auto_records_the_parameter_it_chose(tmp_path):
    """adjust=auto on the drag robot's two-pump stall: the choice and its scores are in the
    learner history, summary.json, the trial's MLflow run and the report."""
    from mlflow.tracking import MlflowClient

    from pipeline.report import job_at, write_report
    from stages.vocabulary import TASK_PARAMETERS

    uri = f"sqlite:///{tmp_path}/mlflow.db"
    config = compose(["seed=0", "robot=drag", "demo=two_pump", "model=parametric", "adjust=auto",
                      "trials.max=4", f"tracking.uri={uri}", "tracking.experiment=auto"])
    job = tmp_path / "job"
    summary = run_job(config, job)
    trials = summary["trials"]
    stall = next(t for t in trials if t["stalled"])
    chosen = stall["chosen"]
    assert chosen in TASK_PARAMETERS
    assert {f"choice_score_{name}" for name in TASK_PARAMETERS} <= set(stall)
    assert stall[f"choice_score_{chosen}"] == max(stall[f"choice_score_{n}"]
                                                  for n in TASK_PARAMETERS)
    after = next(t for t in trials if t["trial"] == stall["trial"] + 1)
    assert after["searched"] == chosen and after[chosen] != 0.0
    history = json.loads((job / "trials" / "4" / "learner.json").read_text())["history"]
    choice = next(h["choice"] for h in history if h.get("choice"))
    assert choice["parameter"] == chosen and set(choice["details"]) == set(TASK_PARAMETERS)
    client = MlflowClient(tracking_uri=uri)
    experiment = client.get_experiment_by_name("auto")
    children = client.search_runs([experiment.experiment_id],
                                  f"tags.trial = '{stall['trial']}'")
    assert [c.data.tags["chosen"] for c in children] == [chosen]
    assert f"choice_score_{chosen}" in children[0].data.metrics
    report = write_report([job_at(job)], tmp_path / "report", "test").read_text()
    assert "adjust=auto: the task parameter chosen" in report
