"""DVC experiments compare as DVC users expect: `dvc exp show`, `dvc exp diff` and
`dvc plots diff` between two `dvc exp run -S ...` experiments, and a queued grid.

The metrics and plot files are committed to git (uncached outputs of the report stage), so each
experiment's commit holds them. The experiments run in a fresh copy of the project, MLflow off
(`tracking=off`) except where a queued one checks that it logs to the real repository's store.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest
from runs import dvc

from pipeline.bench.dvc import copy_project
from pipeline.dvcfile import PLOTS, report_stage
from pipeline.project import CODE_FOLDERS, PROJECT_ROOT

METRICS = Path("outputs/metrics.json")
# The default config, MLflow off, and the same with one trial only: the second re-runs the
# trial stages (every one reads trials.max) and the report, not the demonstration and ingestion.
FIRST, SECOND = ("tracking=off",), ("tracking=off", "trials.max=1")
# A grid the run-cache answers but for the report (only it reads `tracking`); with
# tracking=sqlite the report logs to MLflow from the queue's temporary copy.
GRID = "tracking=off,sqlite"


def run_experiment(project: Path, name: str, overrides: tuple[str, ...]) -> dict:
    """`dvc exp run -n NAME -S ...` in the workspace; the metrics file the report wrote."""
    dvc(project, "exp", "run", "-n", name, *(f"-S{o}" for o in overrides))
    return json.loads((project / METRICS).read_text())


def experiments(project: Path) -> dict[str, dict]:
    """`dvc exp show --json`'s experiments of the baseline commit by name: their commit
    (`rev`), metrics (`metrics`), params.yaml (`params`) and executor state (`state`, None
    when run in the workspace)."""
    baseline = next(r for r in json.loads(dvc(project, "exp", "show", "--json"))
                    if r["rev"] != "workspace")
    found = {}
    for entry in baseline["experiments"] or []:
        data = entry["revs"][0]["data"]
        found[entry["name"]] = {
            "rev": entry["revs"][0]["rev"],
            "metrics": data["metrics"][METRICS.as_posix()]["data"],
            "params": data["params"]["params.yaml"]["data"],
            "state": (entry["executor"] or {}).get("state"),
        }
    return found


def shown(metrics: dict) -> dict:
    """A metrics file as `dvc exp show` gives it: without its null entries."""
    return {name: value for name, value in metrics.items() if value is not None}


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> Path:
    """A fresh copy of the project, committed (`dvc exp run` needs a commit)."""
    copy = copy_project(tmp_path_factory.mktemp("dvc_experiments") / "project")
    for key, value in (("user.name", "test"), ("user.email", "test@localhost")):
        subprocess.run(["git", "config", key, value], cwd=copy, check=True)
    return copy


@pytest.fixture(scope="module")
def two_runs(project) -> dict[str, dict]:
    """The metrics files of the FIRST and SECOND experiments, run in the workspace in turn."""
    return {"first": run_experiment(project, "first", FIRST),
            "second": run_experiment(project, "second", SECOND)}


def test_metrics_and_plot_files_are_not_git_ignored():
    """Every file of dvc.yaml's metrics and plots is committable, so experiments' commits
    hold it (DVC reads a revision's uncached outputs from git)."""
    files = [next(iter(entry)) for entry in report_stage()["metrics"]]
    for entry in PLOTS:
        for key, props in (entry.items() if isinstance(entry, dict) else [(entry, {})]):
            y = props.get("y")
            files += list(y) if isinstance(y, dict) else [key]
    assert METRICS.as_posix() in files and len(files) > 5
    ignored = subprocess.run(["git", "check-ignore", "--no-index", *files], cwd=PROJECT_ROOT,
                             capture_output=True, text=True)
    assert ignored.returncode == 1, f"git-ignored: {ignored.stdout}"  # 1: none ignored


def test_the_report_depends_on_all_the_code_its_summary_records():
    """The summary holds the digest of every file `code_digest` reads, so `dvc repro` after a
    change to any of them rewrites it: a fresh clone's repro leaves dvc.lock as committed."""
    deps = report_stage()["deps"]
    assert set(CODE_FOLDERS) <= set(deps)


@pytest.mark.slow
def test_exp_show_holds_both_experiments_metrics(project, two_runs):
    """`dvc exp show --json` gives each experiment the metrics its report wrote."""
    found = experiments(project)
    assert {"first", "second"} <= set(found)
    for name, metrics in two_runs.items():
        assert found[name]["metrics"] == shown(metrics), name
    assert found["second"]["params"]["trials"]["max"] == 1
    assert two_runs["second"]["trials_run"] == 1 < two_runs["first"]["trials_run"]


@pytest.mark.slow
def test_the_default_experiment_commits_the_metrics_and_plots_of_the_project(project, two_runs):
    """The first experiment (the default config; `tracking` changes no result) commits the
    metrics and plot files the project holds: they are current and hold no date, so
    `make repro` leaves the git tree clean."""
    first = experiments(project)["first"]["rev"]
    files = [METRICS.as_posix(), "outputs/plots", "outputs/figures"]
    changed = subprocess.run(["git", "diff", "--stat", "HEAD", first, "--", *files],
                             cwd=project, capture_output=True, text=True, check=True).stdout
    assert not changed, f"`make repro` and commit these files:\n{changed}"


@pytest.mark.slow
def test_exp_diff_names_the_differing_metric_and_param(project, two_runs):
    """`dvc exp diff` between the two experiments: trials_run and trials.max differ."""
    diff = json.loads(dvc(project, "exp", "diff", "first", "second", "--json"))
    trials_run = diff["metrics"][METRICS.as_posix()]["trials_run"]
    assert (trials_run["old"], trials_run["new"]) == (two_runs["first"]["trials_run"], 1)
    assert diff["params"]["params.yaml"]["trials.max"]["new"] == 1


@pytest.mark.slow
def test_plots_diff_gives_every_plot_of_both_experiments(project, two_runs):
    """`dvc plots diff --json` renders every plot of dvc.yaml for both revisions, no errors
    (the HTML needs vega from a CDN; the JSON is what it would draw)."""
    plots = json.loads(dvc(project, "plots", "diff", "first", "second", "--json"))
    assert not plots.get("errors"), plots.get("errors")
    assert len(plots["data"]) == len(PLOTS)
    for name, rendered in plots["data"].items():
        revisions = {r for item in rendered for r in item["revisions"]}
        assert revisions == {"first", "second"}, name
    learning = plots["data"]["outputs/plots/learning.csv"][0]["content"]["data"]["values"]
    assert {row["rev"] for row in learning if row["trial"] == "2"} == {"first"}


@pytest.mark.slow
def test_a_queued_grid_lands_in_exp_show(project, two_runs):
    """`dvc exp run --queue -S tracking=off,sqlite` queues two experiments and
    `dvc exp run --run-all` runs them (starting the queue's worker as `dvc queue start` does)
    and waits for them; both are in `dvc exp show` with the first experiment's metrics, and
    the sqlite one logged to the store of the real repository (DVC_ROOT), not of its copy."""
    before = set(experiments(project))
    dvc(project, "exp", "apply", "first")  # the grid's baseline: the first experiment's lock
    dvc(project, "exp", "run", "--queue", f"-S{GRID}")
    dvc(project, "exp", "run", "--run-all", "-j", "1")
    grid = {name: e for name, e in experiments(project).items() if name not in before}
    assert len(grid) == 2
    assert {e["params"]["tracking"]["enabled"] for e in grid.values()} == {False, True}
    for name, entry in grid.items():
        assert entry["state"] == "success", name
        assert entry["metrics"] == shown(two_runs["first"]), name
    assert (project / "outputs" / "mlflow.db").is_file()
