"""The Rerun recordings of a job, read back from the .rrd files the job writes."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import pytest
import rerun as rr
from rerun.chunk import RrdReader

from pipeline import io
from pipeline.config import job_name
from pipeline.tracking.names import trial_title
from pipeline.tracking.recording import (
    LEGEND_ROOM,
    PROPERTIES,
    REFERENCE_COLOR,
    theta_levels,
    write_recordings,
)


def test_trial_title_names_number_kind_and_outcome():
    """Tabs (and MLflow runs) read 'trial K · kind · outcome'; missing words are left out."""
    assert trial_title({"trial": 2, "kind": "planned", "outcome": "success"}) \
        == "trial 2 · planned · success"
    assert trial_title({"trial": 3}) == "trial 3"


def test_theta_levels_add_every_upright_and_hanging_the_data_reaches():
    """0 and -pi always; theta is unwrapped, so a swing past them adds 2*pi*k and pi*(2k+1)."""
    assert theta_levels(-4.6, 0.07) == {"upright": [0.0], "hanging": [-math.pi]}
    assert theta_levels(-2.0, -1.0) == {"upright": [0.0], "hanging": [-math.pi]}
    wide = theta_levels(-6.5, 3.3)
    assert wide["upright"] == pytest.approx([-2 * math.pi, 0.0])
    assert wide["hanging"] == pytest.approx([-math.pi, math.pi])


def _columns(reader: RrdReader, store) -> dict[str, dict[str, list]]:
    """Every column of one store of an .rrd, by entity path, rows appended (row ids left out)."""
    found: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    for chunk in reader.stream(store=store):
        for column, values in chunk.to_record_batch().to_pydict().items():
            if not column.startswith("rerun.controls."):
                found[chunk.entity_path][column] += values
    return found


@pytest.fixture(scope="module")
def two_jobs(job, tmp_path_factory) -> tuple[list[Path], dict]:
    """The session's job copied twice (two jobs of one config), each with its recordings."""
    folder, summary = job
    copies = []
    for name in ("first", "second"):
        copy = tmp_path_factory.mktemp("rerun") / name
        shutil.copytree(folder, copy)
        write_recordings(copy, [t["trial"] for t in summary["trials"]])
        copies.append(copy)
    return copies, io.read_json(folder / "summary.json")


def test_every_file_verifies_and_has_its_own_recording_id(two_jobs):
    """Two jobs of one config (and each trial's file) never share a recording id."""
    jobs, summary = two_jobs
    files = [path for job in jobs for path in
             [job / "swingup.rrd", *(job / "trials" / str(t["trial"]) / "trial.rrd"
                                     for t in summary["trials"])]]
    verify = subprocess.run([sys.executable, "-m", "rerun_cli", "rrd", "verify", *map(str, files)],
                            capture_output=True, text=True, timeout=120)
    assert verify.returncode == 0, verify.stderr
    ids = [recording.recording_id for path in files for recording in RrdReader(path).recordings()]
    assert len(ids) == len(files) == len(set(ids))


def test_config_digest_and_job_name_are_recording_properties(two_jobs):
    """The digest that used to be the id is kept, with the job's name, as properties."""
    jobs, summary = two_jobs
    for job in jobs:
        properties = _columns(RrdReader(job / "swingup.rrd"), None)[f"/__properties/{PROPERTIES}"]
        assert properties["config_digest"] == [[summary["config_digest"]]]
        assert properties["job"] == [[job_name(summary["config"])]]
        last = summary["trials"][-1]["trial"]
        trial = RrdReader(job / "trials" / str(last) / "trial.rrd")
        assert _columns(trial, None)[f"/__properties/{PROPERTIES}"]["trial"] == [[str(last)]]


def test_tabs_are_titled_with_kind_and_outcome_and_the_last_is_open(two_jobs):
    """One tab per trial, named by trial_title from summary.json; the last trial's opens."""
    jobs, summary = two_jobs
    reader = RrdReader(jobs[0] / "swingup.rrd")
    containers = {path.removeprefix("/"): columns for path, columns
                  in _columns(reader, reader.blueprints()[0]).items()
                  if path.startswith("/container/")}
    [tabs] = [c for c in containers.values() if c["ContainerBlueprint:container_kind"] == [[1]]]
    [contents] = tabs["ContainerBlueprint:contents"]
    titles = [containers[tab]["ContainerBlueprint:display_name"] for tab in contents]
    assert titles == [[[trial_title(t)]] for t in summary["trials"]]
    assert "planned" in titles[-1][0][0] and "success" in titles[-1][0][0]
    assert tabs["ContainerBlueprint:active_tab"] == [[contents[-1]]]


def test_reference_lines_span_each_trial_in_grey(two_jobs):
    """Upright (0) and hanging (-pi) on theta, the workspace limits on x, over the whole trial."""
    jobs, summary = two_jobs
    workspace = summary["config"]["robot"]["hand"]["workspace_m"]
    data = _columns(RrdReader(jobs[0] / "swingup.rrd"), None)
    for t in summary["trials"]:
        root = f"/trial_{t['trial']}"
        end = max(data[f"{root}/theta/actual"]["sim_time"])
        for entity, name, levels in ((f"{root}/theta/upright", "upright", [0.0]),
                                     (f"{root}/theta/hanging", "hanging", [-math.pi]),
                                     (f"{root}/x/workspace", "workspace",
                                      [-workspace, workspace])):
            columns = data[entity]
            assert columns["Scalars:scalars"] == [pytest.approx(levels)] * 2
            assert columns["sim_time"][0].total_seconds() == 0.0
            assert columns["sim_time"][-1] == end
            assert columns["SeriesLines:names"] == [[name] * len(levels)]
            [colors] = columns["SeriesLines:colors"]  # packed 0xRRGGBBAA
            assert [(c >> 24, c >> 16 & 255, c >> 8 & 255) for c in colors] \
                == [REFERENCE_COLOR] * len(levels)


def test_legends_sit_right_of_the_data(two_jobs):
    """Each plot's time axis runs LEGEND_ROOM past its trial's data; its legend is on the right."""
    jobs, summary = two_jobs
    reader = RrdReader(jobs[0] / "swingup.rrd")
    data = _columns(reader, None)
    blueprint = _columns(reader, reader.blueprints()[0])
    right = {rr.blueprint.components.Corner2D.RightTop.value,
             rr.blueprint.components.Corner2D.RightBottom.value}
    plots = [path for path, c in blueprint.items()
             if c.get("ViewBlueprint:class_identifier") == [["TimeSeries"]]]
    assert len(plots) == 2 * len(summary["trials"])  # theta and x per trial
    for view in plots:
        [[origin]] = blueprint[view]["ViewBlueprint:space_origin"]
        end_ns = max(t.value for path, c in data.items() if path.startswith(f"/{origin}/")
                     for t in c.get("sim_time", []))
        [[shown]] = blueprint[f"{view}/TimeAxis"]["TimeAxis:view_range"]
        assert shown["start"] == 0 and shown["end"] >= end_ns * (1 + LEGEND_ROOM) - 1
        [[corner]] = blueprint[f"{view}/PlotLegend"]["PlotLegend:corner"]
        assert corner in right
