"""Where a job's files live: the one module that spells a job folder's paths.

A path is relative to the job folder (`outputs/` for `dvc repro`, Hydra's job folder for a
run). A trial's paths take its number, or a glob's `*` for any trial, so the step declarations
and the dvc.yaml files are written from these functions too. Standard library only:
a DVC stage that skips a trial reads and writes through it and loads nothing else.

    demo/demonstration.csv, demo/balancing.csv   the recorded demonstrations (synthetic ones)
    demo/video.json, demo/video_tracks.npz       a video demonstration's record and markers
    ingest/demonstration.npz, ingest/balancing.npz
    trials/0/learner.json, trials/0/database.npz  the state before trial 1
    trials/K/model.json, plan.npz, record.npz, evaluation.json, learner.json, database.npz
    trials/K/trial.png, trials/K/trial.rrd        a trial's figure and recording
    trials/K/STEP/dvc.yaml, dvc.lock              `dvc repro`'s stage of trial K's step
    summary.json, metrics.json, timings.json, figures/learning.png, plots/*.csv, report/,
    swingup.rrd                                   the job's results
"""

from __future__ import annotations

from collections.abc import Callable

Trial = int | str  # a trial's number, or a glob pattern for one

DEMO = "demo"
DEMO_SWING_UP = "demo/demonstration.csv"
DEMO_BALANCING = "demo/balancing.csv"
# A video demonstration's record (its path, frame rate, scale) and marker pixels per frame
# (`pipeline.video_demo`), for the Rerun recording.
VIDEO_JSON, VIDEO_TRACKS = "demo/video.json", "demo/video_tracks.npz"
INGEST = "ingest"
DEMONSTRATION = "ingest/demonstration.npz"
BALANCING = "ingest/balancing.npz"

SUMMARY = "summary.json"
METRICS = "metrics.json"
TIMINGS = "timings.json"  # an in-process job's step times (the bench reads them)
FIGURES = "figures"
LEARNING_FIGURE = "figures/learning.png"
PLOTS = "plots"
REPORT = "report"
RECORDING = "swingup.rrd"


def trial(k: Trial) -> str:
    """Trial k's folder (0 holds the state before trial 1)."""
    return f"trials/{k}"


def _in_trial(name: str) -> Callable[[Trial], str]:
    """The path of file `name` of a trial's folder, as a function of the trial."""
    return lambda k: f"{trial(k)}/{name}"


model = _in_trial("model.json")  # trial k's fit: task model, balance policy, estimator's length
plan = _in_trial("plan.npz")  # trial k's plan and its target
record = _in_trial("record.npz")  # what happened on the robot
evaluation = _in_trial("evaluation.json")  # the verdict
learner = _in_trial("learner.json")  # the learner state after trial k
database = _in_trial("database.npz")  # the training rows of trials 1..k
trial_figure = _in_trial("trial.png")
trial_recording = _in_trial("trial.rrd")


def dvc_stage(step: str, k: Trial) -> str:
    """The folder of trial k's DVC stage of a step, its dvc.yaml and dvc.lock (`dvc repro`'s
    job folder only: `pipeline.dvcfile`)."""
    return f"{trial(k)}/{step}"


def plot(name: str) -> str:
    """A DVC plot file (`learning`, `theta`, `x`)."""
    return f"{PLOTS}/{name}.csv"
