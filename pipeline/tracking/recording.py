"""A job's Rerun recordings: one `.rrd` per job with every trial, one per trial.

Each trial animates hand and pendulum in 3D and plots demonstrated, target, planned, estimated
and actual theta and x on the `sim_time` timeline; the blueprint shows the robot beside the
plots, one tab per trial.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline import io
from pipeline.config import job_name
from pipeline.steps.layout import trials_that_ran
from stages.vocabulary import FRAME_DT, THETA, X

TIMELINE = "sim_time"

# rerun is imported inside the functions: it is slow to import, and `pipeline.tracking` loads
# this module for every job with tracking on, also with tracking.rerun=false.


@dataclass(frozen=True)
class _Geometry:
    """What the 3D animation needs of the robot."""

    rod_length_m: float = 0.31
    tip_radius_m: float = 0.02
    workspace_m: float = 0.5


SERIES_COLORS = {"demo": (0, 0, 0), "target": (44, 160, 44), "planned": (255, 127, 14),
                 "estimated": (148, 103, 189), "actual": (31, 119, 180)}


def _geometry(config: dict) -> _Geometry:
    """Pendulum and workspace dimensions from the summary's config (defaults if absent)."""
    robot = config.get("robot", {})
    pendulum, hand = robot.get("pendulum", {}), robot.get("hand", {})
    default = _Geometry()
    return _Geometry(
        rod_length_m=float(pendulum.get("rod_length_m", default.rod_length_m)),
        tip_radius_m=float(pendulum.get("tip_radius_m", default.tip_radius_m)),
        # null for a model's own workspace (robot.path): drawn at the default's
        workspace_m=float(hand.get("workspace_m") or default.workspace_m),
    )


def _series(rec, path: str, t: np.ndarray, values: np.ndarray, name: str) -> None:
    """Send one scalar time series in bulk, with its static line style."""
    import rerun as rr

    rec.log(path, rr.SeriesLines(colors=[SERIES_COLORS[name]], names=[name],
                                 widths=[2.0 if name == "actual" else 1.2]), static=True)
    rec.send_columns(path, indexes=[rr.TimeColumn(TIMELINE, duration=np.asarray(t, float))],
                     columns=rr.Scalars.columns(scalars=np.asarray(values, float)))


def _log_trial(rec, trial: int, job: Path, demo, geometry: _Geometry) -> None:
    """Log trial `trial` under trial_K/: the robot in 3D and theta, x series on sim_time."""
    import rerun as rr

    folder = Path(job) / "trials" / str(trial)
    record = io.load_record(folder / "record.npz")
    plan = io.load_plan(folder / "plan.npz")
    root = f"trial_{trial}"
    t = np.asarray(record.t, float)
    time_column = [rr.TimeColumn(TIMELINE, duration=t)]
    theta, x = record.true_states[:, THETA], record.true_states[:, X]
    zeros = np.zeros_like(x)
    length = geometry.rod_length_m
    hand = np.column_stack([x, zeros, zeros])
    tip = np.column_stack([x - length * np.sin(theta), zeros, length * np.cos(theta)])

    rec.log(f"{root}/robot", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    w = geometry.workspace_m
    rec.log(f"{root}/robot/rail", rr.LineStrips3D([[[-w, 0, 0], [w, 0, 0]]], radii=0.004,
                                                  colors=[(128, 128, 128)]), static=True)
    rec.log(f"{root}/robot/hand", rr.Boxes3D(half_sizes=[0.04, 0.03, 0.02],
                                             colors=[(90, 90, 90)]), static=True)
    rec.send_columns(f"{root}/robot/hand", indexes=time_column,
                     columns=rr.Transform3D.columns(translation=hand))
    rec.log(f"{root}/robot/pendulum", rr.LineStrips3D.from_fields(
        radii=[0.006], colors=[(31, 119, 180)]), static=True)
    rec.send_columns(f"{root}/robot/pendulum", indexes=time_column,
                     columns=rr.LineStrips3D.columns(strips=np.stack([hand, tip], axis=1)))
    rec.log(f"{root}/robot/tip", rr.Points3D.from_fields(
        radii=[geometry.tip_radius_m], colors=[(214, 39, 40)]), static=True)
    rec.send_columns(f"{root}/robot/tip", indexes=time_column,
                     columns=rr.Points3D.columns(positions=tip))

    plan_t = np.arange(len(plan.states)) * FRAME_DT
    target_t = np.arange(len(plan.target.states)) * FRAME_DT
    for name, index in (("theta", THETA), ("x", X)):
        _series(rec, f"{root}/{name}/demo", demo.t, demo.states[:, index], "demo")
        _series(rec, f"{root}/{name}/target", target_t, plan.target.states[:, index], "target")
        _series(rec, f"{root}/{name}/planned", plan_t, plan.states[:, index], "planned")
        _series(rec, f"{root}/{name}/estimated", t, record.estimated[:, index], "estimated")
        _series(rec, f"{root}/{name}/actual", t, record.true_states[:, index], "actual")


def _trial_view(trial: int):
    """The blueprint of one trial: 3D robot beside theta and x plots."""
    import rerun.blueprint as rrb

    root = f"trial_{trial}"
    return rrb.Horizontal(
        rrb.Spatial3DView(origin=f"{root}/robot", name=f"trial {trial}: robot"),
        rrb.Vertical(rrb.TimeSeriesView(origin=f"{root}/theta", name="theta (rad)"),
                     rrb.TimeSeriesView(origin=f"{root}/x", name="hand x (m)")),
        name=f"trial {trial}",
    )


def _save_recording(path: Path, application: str, recording_id: str, name: str, blueprint,
                    log) -> None:
    """Write one .rrd atomically: stream into a temporary file, then rename over `path`."""
    import rerun as rr

    with io.atomic_output(Path(path)) as tmp:
        rec = rr.RecordingStream(application, recording_id=recording_id)
        rec.save(str(tmp), default_blueprint=blueprint)
        rec.send_recording_name(name)
        log(rec)
        rec.flush()
        rec.disconnect()


def write_recordings(job: Path, trials: list[int], application: str = "swingup") -> Path:
    """Write job/swingup.rrd with every trial and trials/K/trial.rrd; return the job's file."""
    import rerun.blueprint as rrb

    job = Path(job)
    summary_path = job / "summary.json"
    summary = io.read_json(summary_path) if summary_path.exists() else {}
    config = summary.get("config", {})
    digest = summary.get("config_digest") or uuid.uuid4().hex[:16]
    name = job_name(config) if config else job.name
    geometry = _geometry(config)
    demo = io.load_demonstration(job / "ingest" / "demonstration.npz")
    ran = trials_that_ran(job, trials)

    for k in ran:
        _save_recording(job / "trials" / str(k) / "trial.rrd", application, f"{digest}-trial{k}",
                        f"{name} trial {k}", rrb.Blueprint(_trial_view(k)),
                        lambda rec, k=k: _log_trial(rec, k, job, demo, geometry))

    def log_all(rec) -> None:
        """Every trial into the job's recording."""
        for k in ran:
            _log_trial(rec, k, job, demo, geometry)

    path = job / "swingup.rrd"
    views = [_trial_view(k) for k in ran]
    blueprint = rrb.Blueprint(rrb.Tabs(*views)) if views else None
    _save_recording(path, application, digest, name, blueprint, log_all)
    return path

