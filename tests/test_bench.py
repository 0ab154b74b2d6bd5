"""`python -m pipeline.bench`: it writes every figure it promises (timings are not tested)."""

from __future__ import annotations

import json
import sys

import pytest

from pipeline.bench.cli import MISSING_CASADI, main
from pipeline.bench.imports import entry_points
from pipeline.bench.table import README_BEGIN, README_END, update_readme
from pipeline.project import PROJECT_ROOT

KEYS = ("plan_parametric_one_pump_ms", "ipopt_parametric_one_pump_ms", "plan_vs_ipopt_time_ratio",
        "plan_vs_ipopt_cost_ratio", "plan_nonparametric_one_pump_ms", "executor_vs_mj_step_ratio",
        "default_job_s", "plan_parametric_two_pump_ms",
        "ipopt_parametric_two_pump_ms", "plan_time_horizon_exponent", "lwr_query_ms_1k",
        "lwr_query_ms_10k", "lwr_query_size_exponent", "default_job_peak_mb", "import_max_s",
        "default_job_untracked_s", "default_job_compute_s", "default_job_overhead_ratio",
        "tracking_cost_ratio", "plan_nonparametric_vs_parametric_ratio", "import_fit_s",
        "import_report_s")  # --quick leaves out the sweep and `dvc repro`


def test_without_casadi_the_bench_says_how_to_install_it(monkeypatch, capsys, tmp_path):
    """One line naming the extra, exit status 2, nothing written."""
    monkeypatch.setitem(sys.modules, "casadi", None)  # makes `import casadi` fail
    output = tmp_path / "bench.json"
    assert main(["--output", str(output)]) == 2
    assert capsys.readouterr().err.strip() == MISSING_CASADI
    assert not output.exists()


@pytest.mark.slow
def test_the_quick_bench_writes_every_key(tmp_path):
    """--quick runs every measurement but the sweep and DVC (fewer repeats, smaller growth
    runs)."""
    pytest.importorskip("casadi")
    output = tmp_path / "bench.json"
    assert main(["--quick", "--output", str(output)]) == 0
    results = json.loads(output.read_text())
    missing = [key for key in KEYS if not isinstance(results.get(key), int | float)]
    assert not missing
    assert results["quick"] is True and results["cores"] >= 1
    # The IPOPT yardstick solved the same problem to the same optimum (a wrong formulation
    # would not agree to 1%; this is a check of the problem, not of the speed).
    assert results["ipopt_parametric_one_pump_status"] == "Solve_Succeeded"
    assert abs(results["plan_vs_ipopt_cost_ratio"] - 1.0) < 0.01


# The libraries a stage process may load before its work, beyond numpy, scipy, OmegaConf and
# MuJoCo: fit's python-control for the LQR (it brings matplotlib itself), execute's filterpy
# for the estimator, demonstrate's OpenCV to check a video; MLflow and Rerun are loaded by the
# report's work (matplotlib its figures), scikit-learn by the nonparametric model's.
HEAVY = {"sklearn", "control", "matplotlib", "filterpy", "mlflow", "rerun", "hydra", "cv2"}
ALLOWED = {"demonstrate": {"cv2"}, "fit": {"control", "matplotlib"}, "execute": {"filterpy"},
           "report": {"matplotlib"},  # it draws the report's figures
           "run": {"hydra", "cv2"}}


@pytest.mark.parametrize("name", entry_points())
def test_a_stage_entry_point_imports_only_the_libraries_its_stage_uses(name):
    """Each DVC stage's process (and the app's) loads the heavy libraries its own work uses
    and no other: a step importing another step's libraries would pay seconds for nothing."""
    import subprocess

    code = (entry_points()[name] + "; import sys; "
            "print(' '.join(sorted({m.split('.')[0] for m in sys.modules})))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True, cwd=PROJECT_ROOT).stdout.split()
    assert set(loaded) & HEAVY == ALLOWED.get(name, set())


def test_the_readme_table_is_written_between_its_markers(tmp_path):
    """`--readme` replaces what stands between the markers and nothing else; the README has
    them once each."""
    text = (PROJECT_ROOT / "README.md").read_text()
    assert text.count(README_BEGIN) == text.count(README_END) == 1
    readme = tmp_path / "README.md"
    readme.write_text(f"top\n{README_BEGIN}\nold\n{README_END}\nbottom\n")
    update_readme(readme, "new table")
    assert readme.read_text() == (f"top\n{README_BEGIN}\nnew table\n{README_END}\n"
                                  "bottom\n")
