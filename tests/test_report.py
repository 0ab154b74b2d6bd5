"""`python -m pipeline.report`: trials to success over seeds, the paper's numbers beside ours."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from pipeline import report
from pipeline.config import compose
from pipeline.project import PROJECT_ROOT


def _summary(seed: int, success_on: int | None, n_trials: int, overrides: list[str],
             delta_theta: list[float] | None = None) -> dict:
    """A job's summary.json as `pipeline.steps.summarize` writes it, with chosen outcomes."""
    config = compose([f"seed={seed}", "tracking=off", *overrides])
    trials = []
    for k in range(1, n_trials + 1):
        success = k == success_on
        trials.append({
            "trial": k, "kind": "imitation" if k == 1 else "planned", "success": success,
            "outcome": "success" if success else "undershoot",
            "max_height": 1.0 if success else 0.3 + 0.1 * k,
            "alpha1": None if k == 1 else 0.007, "alpha2": None if k == 1 else 0.57,
            "delta_theta": (delta_theta or [0.0] * n_trials)[k - 1], "c": 0.0,
            "stalled": k == 3 and not success, "stall_reasons": "no_rise" if k == 3 else "",
        })
    return {"config": config.as_dict(), "config_digest": config.digest(),
            "success": success_on is not None, "trials_to_success": success_on,
            "trials": trials}


def _write_jobs(folder: Path, summaries: list[dict]) -> None:
    """Job folders holding only their summary.json."""
    for i, summary in enumerate(summaries):
        (folder / f"job{i}").mkdir(parents=True)
        (folder / f"job{i}" / "summary.json").write_text(json.dumps(summary))


def test_trials_to_success_median_counts_a_failed_seed_as_never(tmp_path):
    """Median and range over seeds: a seed without success is later than any trial."""
    one = [_summary(s, t, t or 8, ["demo=one_pump"]) for s, t in enumerate([2, 3, None])]
    two = [_summary(s, t, t or 8, ["demo=two_pump"]) for s, t in enumerate([None, None, 4])]
    configurations = report.group([report.Job(s, None) for s in one + two])
    by_demo = {c.choices["demo.name"]: c for c in configurations}
    assert by_demo["one_pump"].median() == 3 and by_demo["two_pump"].median() is None
    table = report.success_table(configurations)
    assert "| 3 | 2 | 3 | 2-3 | seed 0: trial 2, seed 1: trial 3, seed 2: none |" in table
    assert "| 3 | 1 | – | 4 | seed 0: none, seed 1: none, seed 2: trial 4 |" in table
    lone = report.group([report.Job(_summary(0, 2, 2, ["demo=one_pump"]), None)])
    assert "| 1 | 1 | 2 | one seed | seed 0: trial 2 |" in report.success_table(lone)
    assert by_demo["two_pump"].representative().seed == 0  # the median (never): lowest seed


def test_configurations_are_named_by_the_settings_that_vary():
    """Jobs differing in a setting beyond the four choices form their own configurations."""
    jobs = [report.Job(_summary(s, 4, 4, ["robot=drag", f"robot.pendulum.air_density_kg_m3={d}"]),
                       None) for d in (9.0, 10.0) for s in (0, 1)]
    configurations = report.group(jobs)
    assert len(configurations) == 2 and all(len(c.jobs) == 2 for c in configurations)
    assert {c.label.split(" [")[1] for c in configurations} == {
        "robot.pendulum.air_density_kg_m3=9.0]", "robot.pendulum.air_density_kg_m3=10.0]"}


def test_paper_claims_state_the_difference():
    """One-pump parametric on trial 2 is the paper's trial; two-pump Δθ on trial 4 is one early;
    pure model-based two-pump learning that never succeeds is a stall as in the paper."""
    jobs = [_summary(s, 2, 2, []) for s in range(3)]
    jobs += [_summary(s, 4, 4, ["demo=two_pump", "robot=drag"], [0, 0, 0, 0.5]) for s in range(3)]
    jobs += [_summary(s, None, 8, ["demo=two_pump", "robot=drag", "adjust=none"])
             for s in range(3)]
    table = report.claims_table(report.group([report.Job(s, None) for s in jobs]))
    rows = {line.split(" | ")[0].lstrip("| "): line for line in table.splitlines()}
    assert "same trial as the paper" in rows["One-pump, parametric model: swing-up succeeds "
                                            "(Figure 5)"]
    assert "1 trial earlier than the paper" in rows[
        "Two-pump, parametric with Δθ search: succeeds (Figure 9, Table 1)"]
    assert "stalls on the same trial as the paper" in rows[
        "Two-pump, parametric, no adjustment: learning stalls (Figure 7, Table 1)"]
    assert "not run" in rows["Two-pump, nonparametric with c search: succeeds (Figure 10)"]
    alpha = rows["Eq. 1 fitted to trial 1, one-pump (§6.1)"]
    assert "(range" in alpha  # three seeds: a range; one seed has none (test_report_of_one_job)


def test_report_of_one_job_is_in_plain_words_and_world_readable(tmp_path):
    """One job: '1 job', no range over one seed, the seed's trial in words; the report folder
    and its files are as readable as any other output (the umask's, not mkdtemp's 0700)."""
    out = report.write_report([report.Job(_summary(0, 2, 2, []), None)], tmp_path / "report",
                              "test", stamped=False)
    text = out.read_text()
    assert "1 job in 1 configuration." in text and "seed 0: trial 2" in text
    assert "(range" not in text
    umask = os.umask(0)
    os.umask(umask)
    for path in (out.parent, *out.parent.iterdir()):
        expected = (0o777 if path.is_dir() else 0o666) & ~umask
        assert stat.S_IMODE(path.stat().st_mode) == expected, path


def test_the_report_states_each_trials_band_aim_and_arrival(tmp_path):
    """A planned trial's catchable band, target and energies are a row of the transition
    target's table, and every aimed trial a dot of its figure; the imitation is not."""
    summary = _summary(0, 3, 3, [])
    for t, arrived in zip(summary["trials"][1:], (0.83, 0.98), strict=True):
        t.update(band_parameter="c", band_low=-0.45, band_high=0.1, band_energy_low=0.975,
                 band_energy_high=1.032, band_centre=-0.2, aim_energy=1.004,
                 planned_energy=1.007, arrival_energy=arrived, c=-0.2)
    out = report.write_report([report.Job(summary, None)], tmp_path / "report", "test",
                              stamped=False)
    text = out.read_text()
    assert "## The transition target" in text and "![Arrived" in text
    assert "| 2 | c -0.45..+0.10 (e 0.975-1.032) | -0.200 | 0.000 | 1.004 | 1.007 | 0.830 |" in text
    assert "| 1 | c" not in text and "| 1 | demonstrated" not in text
    assert (out.parent / "arrivals.png").stat().st_size > 10_000


def _report_cli(*args: str) -> subprocess.CompletedProcess:
    """`python -m pipeline.report ARGS` from the project root."""
    return subprocess.run([sys.executable, "-m", "pipeline.report", *args], capture_output=True,
                          text=True, cwd=PROJECT_ROOT, timeout=300)


@pytest.mark.parametrize("make_source, message", [
    (lambda tmp: str(tmp / "empty"), "no summary.json below it"),
    (lambda tmp: "no-such-experiment", "neither a folder nor an MLflow experiment"),
])
def test_a_source_without_jobs_is_one_line_exit_2(tmp_path, make_source, message):
    """An empty folder or an unknown experiment: one line, status 2, no report written."""
    (tmp_path / "empty").mkdir()
    uri = f"sqlite:///{tmp_path}/mlflow.db"
    result = _report_cli(make_source(tmp_path), "--out", str(tmp_path / "report"),
                         "--tracking-uri", uri)
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.returncode == 2 and len(lines) == 1 and message in lines[0], result.stderr
    assert not (tmp_path / "report").exists()


@pytest.mark.slow
def test_two_pump_sweep_on_the_drag_robot_and_its_report(tmp_path):
    """The paper's §6.2-6.3 as a short sweep on 2 joblib workers, then its report, from the
    job folders and from the MLflow experiment: on the drag robot pure model-based learning
    stalls (recorded by trial 3) and Δθ search, starting at 0.5 rad, succeeds by trial 5."""
    uri = f"sqlite:///{tmp_path}/mlflow.db"
    result = subprocess.run(
        [sys.executable, "-m", "pipeline.run", "-m", "robot=drag", "demo=two_pump",
         "model=parametric", "adjust=none,delta_theta", "seed=0", "trials.max=5",
         "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", f"hydra.sweep.dir={tmp_path}/sweep",
         f"tracking.uri={uri}", "tracking.experiment=two_pump", "tracking.rerun=false"],
        capture_output=True, text=True, cwd=PROJECT_ROOT, timeout=900,
    )
    assert result.returncode == 0, result.stderr
    summaries = {s["config"]["adjust"]["strategy"]: s for s in (
        json.loads(p.read_text()) for p in (tmp_path / "sweep").glob("*/summary.json"))}
    baseline, searched = summaries["none"], summaries["delta_theta"]
    assert baseline["trials_to_success"] is None
    stalls = [t["stalled"] for t in baseline["trials"]]
    assert not any(stalls[:2]) and stalls[2], stalls  # a stall needs two planned trials
    k = searched["trials_to_success"]
    assert k is not None and k <= 5, searched["trials"]
    shifts = [t["delta_theta"] for t in searched["trials"]]
    assert shifts[:3] == [0.0, 0.0, 0.0] and shifts[3] == 0.5, shifts  # Table 1, trial 4

    from_folder = _report_cli(str(tmp_path / "sweep"), "--out", str(tmp_path / "a"))
    from_mlflow = _report_cli("two_pump", "--tracking-uri", uri, "--out", str(tmp_path / "b"))
    assert from_folder.returncode == 0 and from_mlflow.returncode == 0, from_mlflow.stderr
    texts = [(tmp_path / d / "report.md").read_text() for d in ("a", "b")]
    for text, folder in zip(texts, ("a", "b"), strict=True):
        assert "robot=drag demo=two_pump model=parametric adjust=none | 1 | 0 | – |" in text
        assert f"| 1 | 1 | {k} | one seed | seed 0: trial {k} |" in text
        assert "2 jobs in 2 configurations" in text
        assert "## Table 1" in text and "| 4 | 0.0" in text
        for image in ("trials_to_success.png", "figure7_0.png", "figure9_1.png"):
            assert (tmp_path / folder / image).stat().st_size > 10_000
    section = "## The paper's results beside ours"
    assert texts[0].split(section)[1] == texts[1].split(section)[1]
