"""Where a job's files live: the one module that spells a job folder's paths.

A path is relative to the job folder (`outputs/` for `dvc repro`, Hydra's job folder for a
run). A trial's paths take its number, or a placeholder for one (dvc.yaml's `${key}`), so the
step declarations and dvc.yaml are written from these functions too. Standard library only:
a DVC stage that skips a trial reads and writes through it and loads nothing else.

    demo/demonstration.csv, demo/balancing.csv   the recorded demonstrations (synthetic ones)
    demo/video.json, demo/video_tracks.npz       a video demonstration's record and markers
    ingest/demonstration.npz, ingest/balancing.npz
    trials/0/learner.json, trials/0/database.npz  the state before trial 1
    trials/K/model.json, plan.npz, record.npz, evaluation.json, learner.json, database.npz
    trials/K/trial.png, trials/K/trial.rrd        a trial's figure and recording
    summary.json, metrics.json, timings.json, figures/learning.png, plots/*.csv, report/,
    swingup.rrd                                   the job's results
"""

from __future__ import annotations

Trial = int | str  # a trial's number, or a placeholder for it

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


def model(k: Trial) -> str:
    """Trial k's fit: task model, balance policy, the estimator's pendulum length."""
    return f"{trial(k)}/model.json"


def plan(k: Trial) -> str:
    """Trial k's plan and its target."""
    return f"{trial(k)}/plan.npz"


def record(k: Trial) -> str:
    """Trial k's record on the robot."""
    return f"{trial(k)}/record.npz"


def evaluation(k: Trial) -> str:
    """Trial k's verdict."""
    return f"{trial(k)}/evaluation.json"


def learner(k: Trial) -> str:
    """The learner state after trial k."""
    return f"{trial(k)}/learner.json"


def database(k: Trial) -> str:
    """The training rows of trials 1..k."""
    return f"{trial(k)}/database.npz"


def trial_figure(k: Trial) -> str:
    """Trial k's figure."""
    return f"{trial(k)}/trial.png"


def trial_recording(k: Trial) -> str:
    """Trial k's Rerun recording."""
    return f"{trial(k)}/trial.rrd"


def plot(name: str) -> str:
    """A DVC plot file (`learning`, `theta`, `x`)."""
    return f"{PLOTS}/{name}.csv"
