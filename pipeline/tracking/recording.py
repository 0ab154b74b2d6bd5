"""A job's Rerun recordings: one `.rrd` per job with every trial, one per trial.

Each trial animates hand and pendulum in 3D and plots demonstrated, target, planned, estimated
and actual theta and x on the `sim_time` timeline, with grey reference lines at upright and
hanging (theta) and at the workspace limits (x); the blueprint shows the robot beside the plots,
one tab per trial named by `trial_title`. Every file gets a fresh recording id, so two jobs of
one config opened together stay two recordings; config digest and job name are properties.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from pipeline import atomic, io
from pipeline.config import job_name
from pipeline.steps import layout
from pipeline.steps.skip import trials_that_ran
from pipeline.tracking.names import trial_title
from pipeline.tracking.video_view import ROOT as VIDEO_ROOT
from pipeline.tracking.video_view import log_video, video_of, video_view
from stages.vocabulary import FRAME_DT, THETA, X

TIMELINE = "sim_time"



@dataclass(frozen=True)
class _Geometry:
    """What the 3D animation needs of the robot."""

    rod_length_m: float
    tip_radius_m: float
    workspace_m: float
    # False for a model's own workspace (robot.path), which the summary does not state: the rail
    # is drawn over the hand's travel and no limit lines are drawn
    workspace_known: bool


SERIES_COLORS = {"demo": (0, 0, 0), "target": (44, 160, 44), "planned": (255, 127, 14),
                 "estimated": (148, 103, 189), "actual": (31, 119, 180)}
REFERENCE_COLOR = (150, 150, 150)
REFERENCE_WIDTH = 0.8
PROPERTIES = "swingup"  # the recording-property group holding config digest and job name
# the plots' time axis runs this fraction past the data: an empty strip that holds the legend
LEGEND_ROOM = 0.3
# the 3D view looks at the swing plane (x, z) face on, from -y, a little above the rail
EYE = {"position": (0.0, -1.7, 0.3), "look_target": (0.0, 0.0, 0.05), "eye_up": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class _Trial:
    """One trial as the recording draws it: its summary entry, record and plan."""

    entry: dict  # the summary's entry for it, at least {"trial": K}
    record: object
    plan: object
    end_s: float  # the last time any of its plotted series reaches


def _load_trial(job: Path, entry: dict, demo) -> _Trial:
    """Trial entry["trial"]'s record and plan from its folder."""
    job, k = Path(job), entry["trial"]
    record = io.load_record(job / layout.record(k))
    plan = io.load_plan(job / layout.plan(k))
    longest = max(len(plan.states), len(plan.target.states)) - 1
    return _Trial(entry, record, plan, float(max(record.t[-1], demo.t[-1], longest * FRAME_DT)))


def _geometry(robot: dict, trials: list[_Trial]) -> _Geometry:
    """Pendulum and workspace dimensions from the summary's robot config; a model's own
    workspace (null: robot.path) is drawn as far as the hand went in the trials."""
    pendulum, workspace = robot["pendulum"], robot["hand"]["workspace_m"]
    travel = max((float(np.abs(t.record.true_states[:, X]).max()) for t in trials), default=0.0)
    return _Geometry(
        rod_length_m=float(pendulum["rod_length_m"]), tip_radius_m=float(pendulum["tip_radius_m"]),
        workspace_m=travel if workspace is None else float(workspace),
        workspace_known=workspace is not None,
    )


def _series(rec, path: str, t: np.ndarray, values: np.ndarray, name: str) -> None:
    """Send one scalar time series in bulk, with its static line style."""

    rec.log(path, rr.SeriesLines(colors=[SERIES_COLORS[name]], names=[name],
                                 widths=[2.0 if name == "actual" else 1.2]), static=True)
    rec.send_columns(path, indexes=[rr.TimeColumn(TIMELINE, duration=np.asarray(t, float))],
                     columns=rr.Scalars.columns(scalars=np.asarray(values, float)))


def _reference(rec, path: str, span: tuple[float, float], levels: list[float],
               name: str) -> None:
    """Grey horizontal lines at `levels` over the time `span`, all named `name`."""

    n = len(levels)
    rec.log(path, rr.SeriesLines(colors=[REFERENCE_COLOR] * n, names=[name] * n,
                                 widths=[REFERENCE_WIDTH] * n), static=True)
    rec.send_columns(path, indexes=[rr.TimeColumn(TIMELINE, duration=np.asarray(span, float))],
                     columns=rr.Scalars.columns(scalars=np.tile(np.asarray(levels, float), (2, 1))))


def theta_levels(lo: float, hi: float) -> dict[str, list[float]]:
    """Upright (even multiples of pi) and hanging (odd) levels: 0 and -pi, and any in [lo, hi]."""
    # theta is unwrapped: a swing past upright or a fall the other way reaches 2*pi*k or pi*(2k+1)
    ks = set(range(int(np.ceil(lo / np.pi)), int(np.floor(hi / np.pi)) + 1)) | {0, -1}
    return {"upright": [k * np.pi for k in sorted(ks) if k % 2 == 0],
            "hanging": [k * np.pi for k in sorted(ks) if k % 2 != 0]}


def _log_trial(rec, trial: _Trial, demo, geometry: _Geometry) -> None:
    """Log a trial under trial_K/: the robot in 3D and theta, x series on sim_time."""

    record, plan = trial.record, trial.plan
    root = f"trial_{trial.entry['trial']}"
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

    span = (0.0, trial.end_s)
    plotted = np.concatenate([demo.states[:, THETA], plan.target.states[:, THETA],
                              plan.states[:, THETA], record.estimated[:, THETA], theta])
    for name, levels in theta_levels(plotted.min(), plotted.max()).items():
        _reference(rec, f"{root}/theta/{name}", span, levels, name)
    if geometry.workspace_known:
        _reference(rec, f"{root}/x/workspace", span, [-w, w], "workspace")


def _trial_view(trial: _Trial):
    """The blueprint of one trial: 3D robot beside theta and x plots, legends right of the data."""

    root = f"trial_{trial.entry['trial']}"
    title = trial_title(trial.entry)
    shown = rrb.TimeRange(start=rrb.TimeRangeBoundary.absolute(seconds=0.0),
                          end=rrb.TimeRangeBoundary.absolute(
                              seconds=trial.end_s * (1.0 + LEGEND_ROOM)))

    def plot(name: str, label: str):
        """A time series view of trial_K/name with its legend in the empty strip."""
        return rrb.TimeSeriesView(origin=f"{root}/{name}", name=label,
                                  axis_x=rrb.TimeAxis(view_range=shown),
                                  plot_legend=rrb.PlotLegend(corner=rrb.Corner2D.RightTop))

    return rrb.Horizontal(
        rrb.Spatial3DView(origin=f"{root}/robot", name=f"{title}: robot",
                          eye_controls=rrb.EyeControls3D(**EYE)),
        rrb.Vertical(plot("theta", "theta (rad)"), plot("x", "hand x (m)")),
        column_shares=[2, 3], name=title,
    )


def _save_recording(path: Path, application: str, name: str, properties: dict[str, str],
                    blueprint, log) -> None:
    """Write one .rrd atomically under a fresh recording id, `properties` as its properties."""

    with atomic.atomic_output(Path(path)) as tmp:
        # a fresh id per file: the viewer merges files of one id into one recording
        rec = rr.RecordingStream(application, recording_id=uuid.uuid4())
        rec.save(str(tmp), default_blueprint=blueprint)
        rec.send_recording_name(name)
        rec.send_property(PROPERTIES, rr.AnyValues(**properties))
        log(rec)
        rec.flush()
        rec.disconnect()


def write_recordings(job: Path, trials: list[int], application: str = "swingup") -> Path:
    """Write job/swingup.rrd with every trial and trials/K/trial.rrd; return the job's file
    (from the job's files and its summary.json)."""
    job = Path(job)
    summary = io.read_json(job / layout.SUMMARY)
    config = summary["config"]
    name = job_name(config)
    properties = {"job": name, **{key: summary[key] for key in ("config_digest", "code_digest")
                                  if summary.get(key)}}
    demo = io.load_demonstration(job / layout.DEMONSTRATION)
    ran = trials_that_ran(job, trials)
    # a trial missing from the summary is titled by its number alone
    entries = {k: {"trial": k} for k in ran} | {
        e["trial"]: e for e in summary.get("trials", []) if e.get("trial") in ran}
    loaded = [_load_trial(job, entries[k], demo) for k in ran]
    geometry = _geometry(config["robot"], loaded)

    for trial in loaded:
        k = trial.entry["trial"]
        _save_recording(job / layout.trial_recording(k), application,
                        f"{name} {trial_title(trial.entry)}", {**properties, "trial": str(k)},
                        rrb.Blueprint(_trial_view(trial)),
                        lambda rec, trial=trial: _log_trial(rec, trial, demo, geometry))

    video = video_of(job)

    def log_all(rec) -> None:
        """Every trial into the job's recording, and a video demonstration's video."""
        for trial in loaded:
            _log_trial(rec, trial, demo, geometry)
        if video:
            log_video(rec, *video, TIMELINE)
            for name, index in (("theta", THETA), ("x", X)):
                _series(rec, f"{VIDEO_ROOT}/{name}/demo", demo.t, demo.states[:, index], "demo")

    path = job / layout.RECORDING
    # the video's tab after the trials'; the last trial opens first: the one the job ended on
    views = [_trial_view(trial) for trial in loaded] + ([video_view()] if video else [])
    blueprint = rrb.Blueprint(rrb.Tabs(*views, active_tab=len(loaded) - 1)) if views else None
    _save_recording(path, application, name, properties, blueprint, log_all)
    return path

