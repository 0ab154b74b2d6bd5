"""The step sequence: one declaration for the in-process loop and DVC's stages, every file a
step reads declared, and a trial after the success written without any library."""

from __future__ import annotations

import importlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml

from pipeline import io
from pipeline.dvc_params import composed_params
from pipeline.project import PROJECT_ROOT
from pipeline.steps import layout
from pipeline.steps.loop import WORK
from pipeline.steps.sequence import STEPS, TRIAL_STEPS, Step
from pipeline.steps.skip import marker_bytes, stand_in, trial_runs, trials_that_ran
from pipeline.steps.summary import summarize


def test_the_steps_are_the_papers_order():
    assert list(STEPS) == ["demonstrate", "ingest", "fit", "plan", "execute", "evaluate"]


def test_a_step_is_the_function_of_its_name_in_its_module():
    """The loop's functions are the ones a DVC stage imports by the step's declaration."""
    assert set(WORK) == set(STEPS.values())
    for step, work in WORK.items():
        assert work is getattr(importlib.import_module(step.module), step.name)


def test_a_trial_after_success_stands_in_for_its_outputs(job, config, tmp_path):
    """DVC's trial stages after the success write skip markers (numpy reads the `.npz` ones)
    and carry the learner's state, and the summary is the in-process loop's."""
    folder, summary = job
    k = summary["trials_to_success"] + 1
    copy = tmp_path / "job"
    shutil.copytree(folder, copy)
    assert not trial_runs(copy, k, config.trials.max)
    for step in TRIAL_STEPS:
        stand_in(copy, step, k)
    assert io.read_json(copy / layout.evaluation(k)) == {"skipped": True}
    assert io.read_npz(copy / layout.record(k))["skipped"]
    for carried in (layout.learner, layout.database):
        assert (copy / carried(k)).read_bytes() == (copy / carried(k - 1)).read_bytes()
    assert trials_that_ran(copy, range(1, k + 1)) == list(range(1, k))
    assert summarize(config, copy, k)["trials"] == summary["trials"]


def test_an_npz_marker_is_what_numpy_writes(tmp_path):
    np.savez(tmp_path / "marker.npz", skipped=True)
    assert marker_bytes("plan.npz") == (tmp_path / "marker.npz").read_bytes()


# Runs DVC's stage entry point on a project folder, once per stage, and prints per stage the
# files under outputs/ it opened to read (Python's audit events see every open).
TRACE = """
import json, os, sys
from pathlib import Path
from pipeline import dvc_stages
outputs, reads = Path("outputs").resolve(), []
WRITING = os.O_WRONLY | os.O_RDWR | os.O_CREAT
def hook(event, args):
    if event != "open" or not isinstance(args[0], str):
        return
    mode, flags = args[1], args[2]
    if (mode is None and not flags & WRITING) or (mode and not set(mode) & set("wax+")):
        path = Path(args[0]).resolve()
        if path.is_relative_to(outputs):
            reads.append(path.relative_to(outputs).as_posix())
sys.addaudithook(hook)
trace = {}
for stage in json.loads(sys.argv[1]):
    reads.clear()
    dvc_stages.main(stage)
    trace[" ".join(stage)] = sorted(set(reads))
print(json.dumps(trace))
"""


def traced_reads(folder: Path, overrides: list[str], trials: int) -> dict[str, list[str]]:
    """The job files each DVC stage of trials 1..`trials` opened to read, by stage (`TRACE`)."""
    folder.mkdir()
    (folder / "params.yaml").write_text(yaml.safe_dump(composed_params(overrides)))
    stages = [["demonstrate"], ["ingest"]] + [[s.name, str(k)] for k in range(1, trials + 1)
                                              for s in TRIAL_STEPS]
    done = subprocess.run([sys.executable, "-c", TRACE, json.dumps(stages)], cwd=folder,
                          capture_output=True, text=True, timeout=600, check=True,
                          env={**os.environ, "PYTHONPATH": str(PROJECT_ROOT)})
    return json.loads(done.stdout.splitlines()[-1])


def declared_reads(step: Step, k: int) -> list[str]:
    """The job files a step declares it reads on trial k (fit: the records before k too)."""
    if not step.trial:
        return list(step.reads())
    earlier = [step.earlier(j) for j in range(1, k)] if step.earlier else []
    return [*step.reads(k, k - 1), *earlier]


def covered(path: str, paths: list[str]) -> bool:
    """Whether a job file is one of the paths or inside one of them (a folder)."""
    return any(path == p or path.startswith(f"{p}/") for p in paths)


def test_every_file_a_stage_reads_is_declared_and_read(tmp_path):
    """Each DVC stage, run as DVC runs it, opens only job files its step declares, and each
    file a step declares is read on some trial, with the default config (success on trial 2;
    trial 3's stages read the previous learner state, evaluate the state it carries) or with
    adjust=auto on the mismatched robot (a stall on trial 3, after which auto replans on the
    demonstration to choose)."""
    traces = [traced_reads(tmp_path / "default", ["tracking=off"], 3),
              traced_reads(tmp_path / "auto", ["tracking=off", "robot=drag", "demo=two_pump",
                                                "adjust=auto", "trials.max=4"], 4)]
    for step in TRIAL_STEPS:
        carried = [carry(2) for carry in step.carries]
        assert traces[0][f"{step.name} 3"] == sorted({layout.learner(2), *carried})
    unread = {}
    for step in STEPS.values():
        runs = [(int(stage.split()[1]) if step.trial else 0, read) for trace in traces
                for stage, read in trace.items() if stage.split()[0] == step.name]
        for k, read in runs:
            assert [p for p in read if not covered(p, declared_reads(step, k))] == [], step.name
        # the declaration's files by position, read on at least one trial of one config
        unread[step.name] = [
            i for i in range(len(declared_reads(step, 1)))
            if not any(covered(r, [declared_reads(step, k)[i]]) for k, read in runs
                       for r in read)]
    assert unread == {name: [] for name in STEPS}
    fit_2 = traces[0]["fit 2"]
    assert layout.record(1) in fit_2  # the servo model's records of the trials before


SKIPPED_LOADS = """
import sys
from pipeline import dvc_stages
dvc_stages.main(sys.argv[1:])
print(" ".join(sorted(sys.modules)))
"""
# What a stage skipping its trial may load beyond the standard library: its entry point's
# declarations and file writing, the bad-input error (stages.errors: the class alone), PyYAML
# for params.yaml's trials.max.
SKIP_MODULES = {"pipeline", "pipeline.atomic", "pipeline.dvc_stages", "pipeline.errors",
                "pipeline.steps", "pipeline.steps.layout", "pipeline.steps.sequence",
                "pipeline.steps.skip", "stages", "stages.errors"}


def test_a_stage_after_the_success_loads_no_library(job, tmp_path):
    """The stages of a trial after the success load the modules above and PyYAML, nothing of
    numpy, scipy, MuJoCo, python-control, filterpy, scikit-learn, matplotlib, OmegaConf or
    any stage; their outputs are the markers and the carried learner state."""
    folder, summary = job
    k = summary["trials_to_success"] + 1
    shutil.copytree(folder, tmp_path / "outputs")
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(composed_params(["tracking=off"])))
    env = {**os.environ, "PYTHONPATH": str(PROJECT_ROOT)}
    bare = set(subprocess.run([sys.executable, "-c", "import sys; print(' '.join(sys.modules))"],
                              capture_output=True, text=True, check=True).stdout.split())
    for step in TRIAL_STEPS:
        loaded = set(subprocess.run([sys.executable, "-c", SKIPPED_LOADS, step.name, str(k)],
                                    cwd=tmp_path, capture_output=True, text=True, check=True,
                                    env=env, timeout=120).stdout.split())
        project = {m for m in loaded if m.split(".")[0] in ("pipeline", "stages")}
        assert project == SKIP_MODULES, step.name
        libraries = {m.split(".")[0] for m in loaded - bare} - set(sys.stdlib_module_names)
        # PyYAML's C loader is a Cython module: its runtime comes with it
        assert {m for m in libraries - {"pipeline", "stages"}
                if "cython" not in m} == {"yaml"}, step.name
    outputs = tmp_path / "outputs"
    assert io.read_json(outputs / layout.evaluation(k)) == {"skipped": True}
    assert (outputs / layout.learner(k)).read_bytes() == \
        (outputs / layout.learner(k - 1)).read_bytes()
