"""`python -m pipeline.bench`: it writes every figure it promises (timings are not tested)."""

from __future__ import annotations

import json
import sys

import pytest

from pipeline import bench

KEYS = ("plan_parametric_one_pump_ms", "ipopt_parametric_one_pump_ms", "plan_vs_ipopt_time_ratio",
        "plan_vs_ipopt_cost_ratio", "plan_nonparametric_one_pump_ms", "executor_vs_mj_step_ratio",
        "default_job_s", "sweep8_s", "plan_parametric_two_pump_ms",
        "ipopt_parametric_two_pump_ms", "plan_time_horizon_exponent", "lwr_query_ms_1k",
        "lwr_query_ms_10k", "lwr_query_size_exponent", "default_job_peak_mb", "import_max_s")


def test_without_casadi_the_bench_says_how_to_install_it(monkeypatch, capsys, tmp_path):
    """One line naming the extra, exit status 2, nothing written."""
    monkeypatch.setitem(sys.modules, "casadi", None)  # makes `import casadi` fail
    output = tmp_path / "bench.json"
    assert bench.main(["--output", str(output)]) == 2
    assert capsys.readouterr().err.strip() == bench.MISSING_CASADI
    assert not output.exists()


@pytest.mark.slow
def test_the_quick_bench_writes_every_key(tmp_path):
    """--quick runs every measurement once (smaller growth runs, a sweep of 1-trial jobs)."""
    pytest.importorskip("casadi")
    output = tmp_path / "bench.json"
    assert bench.main(["--quick", "--output", str(output)]) == 0
    results = json.loads(output.read_text())
    missing = [key for key in KEYS if not isinstance(results.get(key), int | float)]
    assert not missing
    assert results["quick"] is True and results["cores"] >= 1
    # The IPOPT yardstick solved the same problem to the same optimum (a wrong formulation
    # would not agree to 1%; this is a check of the problem, not of the speed).
    assert results["ipopt_parametric_one_pump_status"] == "Solve_Succeeded"
    assert abs(results["plan_vs_ipopt_cost_ratio"] - 1.0) < 0.01


def test_stage_entry_points_leave_the_heavy_libraries_to_their_work():
    """Importing a stage entry point loads neither scikit-learn nor python-control (about 1 s
    each): they come with the fit and the balance design that use them (the import target)."""
    import subprocess

    code = ("import sys; import " + ", ".join(bench.STAGE_MODULES) + "; "
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'sklearn', 'control'}))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True, cwd=bench.PROJECT_ROOT).stdout.strip()
    assert loaded == "[]"
