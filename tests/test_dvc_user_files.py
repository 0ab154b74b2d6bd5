"""The user's files (`demo.path`, `demo.balance_path`, `demo.video.path`, `robot.path`) are deps
of the DVC stages that read them, however the keys are set: in params.yaml then `make params`,
or by `dvc exp run -S` (through DVC's own Hydra composition). `dvc status` after the file
changes names the stages; a params.yaml whose `dvc_deps` miss a file is refused.

Each test works in a fresh copy of the project, its files committed as a clone's are.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from runs import dvc

from pipeline.bench.dvc import commit_all, copy_project
from pipeline.config import compose, load_params
from pipeline.config.user_files import DVC_DEPS, USER_FILES
from pipeline.config.user_files import dvc_entry as entry
from pipeline.dvcfile import dvc_files
from pipeline.project import PROJECT_ROOT
from pipeline.steps.demonstrate import designed_swing_up
from pipeline.steps.sequence import STEPS
from pipeline.video_render import Scene, write_video
from stages.errors import InputError

VIDEO = "inputs/swing.mp4"
MODEL = "inputs/cartpole.xml"


@pytest.fixture
def project(tmp_path) -> Path:
    """A fresh copy of the project, with a rendered video and a robot model of the user's."""
    copy = copy_project(tmp_path / "project")
    swing = designed_swing_up(compose(["tracking=off"]))
    write_video(copy / VIDEO, Scene(), swing.t, swing.theta, swing.x)
    for name in ("cartpole.xml", "cartpole_body.xml"):
        (copy / "inputs" / name).write_bytes((copy / "conf/robot/models" / name).read_bytes())
    commit_all(copy)
    return copy


def _status(project: Path) -> dict[str, dict[str, str]]:
    """`dvc status --json`: each stage's changed deps, path to change."""
    return {stage: {path: change for item in changes if isinstance(item, dict)
                    for path, change in item.get("changed deps", {}).items()}
            for stage, changes in json.loads(dvc(project, "status", "--json")).items()}


def _python(project: Path, *args: str) -> str:
    """`python ARGS` in the project's copy, its code first on the path; its output."""
    done = subprocess.run([sys.executable, *args], cwd=project, capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(project), "MPLBACKEND": "Agg"},
                          timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stdout


def _as_exp_run_sets(project: Path, overrides: list[str]) -> None:
    """params.yaml as `dvc exp run -S OVERRIDES` writes it before it reproduces: DVC's Hydra
    composition of conf/ (`compose_and_dump`, with the arguments DVC's queue passes)."""
    _python(project, "-c", "import sys; from dvc.utils.hydra import compose_and_dump; "
            "compose_and_dump('params.yaml', sys.argv[1], None, 'config', sys.argv[2], "
            "sys.argv[3:])", str(project / "conf"), str(project), *overrides)


def _set_in_params_yaml(project: Path, key: str, value: str) -> None:
    """Set dotted `key` in params.yaml by hand, as a user edits it."""
    params = yaml.safe_load((project / "params.yaml").read_text())
    *parents, leaf = key.split(".")
    node = params
    for part in parents:
        node = node[part]
    node[leaf] = value
    (project / "params.yaml").write_text(yaml.safe_dump(params, sort_keys=False))


def test_each_step_depends_on_the_files_it_reads_through_params_yaml():
    """A stage per step names `${dvc_deps.<key>}` for each user's file its step reads, and a
    trial step's dvc.yaml takes dvc_deps from the root's params.yaml."""
    files = dvc_files()
    texts = "\n".join(files.values())
    for step in STEPS.values():
        for key in step.files:
            assert f"${{{DVC_DEPS}.{entry(key)}}}" in texts
    assert set(STEPS["demonstrate"].files) == set(USER_FILES.values())
    assert all(step.files == ("robot.path",) for name, step in STEPS.items()
               if name != "demonstrate")
    trial_files = [text for path, text in files.items() if path.parts[0] == "outputs"]
    assert all("vars:\n- ../../../../params.yaml:dvc_deps\n" in t for t in trial_files)


def test_a_null_keys_entry_names_a_file_every_step_stage_depends_on():
    """`unset.None` is the stages' entry point: a key that names no file adds no dep."""
    params = yaml.safe_load((PROJECT_ROOT / "params.yaml").read_text())
    placeholder = params[DVC_DEPS]["unset"]["None"]
    assert all(params[DVC_DEPS][name] == placeholder for name in USER_FILES)
    for path, text in dvc_files().items():
        for name, stage in yaml.safe_load(text)["stages"].items():
            body = stage.get("do", stage)
            if name != "report":
                assert placeholder in body["deps"], (path, name)


def test_a_video_set_in_params_yaml_is_kept_by_make_params_and_dvc_status_sees_it_change(
        project):
    _set_in_params_yaml(project, "demo.video.path", VIDEO)
    out = _python(project, "-m", "pipeline.dvc_params")  # what `make params` runs first
    assert f"params.yaml: kept demo.video.path='{VIDEO}'" in out
    params = yaml.safe_load((project / "params.yaml").read_text())
    assert params["demo"]["video"]["path"] == VIDEO
    assert params[DVC_DEPS]["demo_video_path"] == VIDEO
    dvc(project, "repro", "demonstrate")
    assert "demonstrate" not in _status(project)
    two = designed_swing_up(compose(["tracking=off", "demo=two_pump"]))  # another video
    write_video(project / VIDEO, Scene(blur=True), two.t, two.theta, two.x)
    changed = {stage: deps for stage, deps in _status(project).items() if VIDEO in deps}
    assert changed == {"demonstrate": {VIDEO: "modified"}}


def test_a_model_set_by_dvc_exp_run_is_a_dep_of_every_step_stage(project):
    _as_exp_run_sets(project, ["robot=mjcf", f"robot.path={MODEL}", "robot.hinge=hinge_1"])
    assert yaml.safe_load((project / "params.yaml").read_text())[DVC_DEPS]["robot_path"] == MODEL
    status = _status(project)
    naming = {stage for stage, deps in status.items() if MODEL in deps}
    assert naming == set(status) - {"report"}
    assert len(naming) == 2 + 4 * 8  # demonstrate, ingest, and each trial step of 8 trials


def test_a_params_yaml_whose_dvc_deps_miss_a_file_is_refused(project):
    """Set by hand without `make params`, the video would be no dep: the stages refuse it."""
    _set_in_params_yaml(project, "demo.video.path", VIDEO)
    with pytest.raises(InputError) as caught:
        load_params(project / "params.yaml")
    message = str(caught.value)
    assert message == (f"{project / 'params.yaml'}: dvc_deps.demo_video_path = "
                       f"'pipeline/dvc_stages.py', but demo.video.path is '{VIDEO}': DVC would "
                       "not see the file change; run `make params`")


@pytest.mark.slow
def test_dvc_exp_run_with_a_video_then_dvc_status_after_it_changes(project):
    """The whole experiment run by `dvc exp run -S demo.video.path=...`; the video changed
    afterwards: `dvc status` names the demonstrate stage, and only it, for the video."""
    dvc(project, "exp", "run", "-S", f"demo.video.path={VIDEO}", "-S", "tracking=off")
    assert not {stage for stage, deps in _status(project).items() if VIDEO in deps}
    with open(project / VIDEO, "ab") as video:
        video.write(b"\0")
    changed = {stage: deps for stage, deps in _status(project).items() if VIDEO in deps}
    assert changed == {"demonstrate": {VIDEO: "modified"}}
