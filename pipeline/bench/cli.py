"""The command: every part of the benchmark, the JSON file, the table."""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from pipeline.bench.dvc import bench_dvc
from pipeline.bench.imports import bench_imports
from pipeline.bench.jobs import bench_jobs
from pipeline.bench.lwr import bench_lwr
from pipeline.bench.planning import (
    bench_horizons,
    bench_nonparametric,
    bench_parametric,
    our_plan,
    planning_case,
)
from pipeline.bench.simulation import bench_executor
from pipeline.bench.table import readme_section, run_facts, table, update_readme
from pipeline.progress import progress
from pipeline.project import PROJECT_ROOT

MISSING_CASADI = ("pipeline.bench needs CasADi for its IPOPT yardstick: "
                  "pip install -e '.[bench]'")

def main(argv: list[str] | None = None) -> int:
    """Run the benchmark, write the JSON file, print the table; exit 2 without CasADi."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.bench")
    parser.add_argument("--quick", action="store_true",
                        help="fewer repeats, smaller growth runs, no sweep and no DVC")
    parser.add_argument("--output", type=Path, default=PROJECT_ROOT / "outputs" / "bench.json")
    parser.add_argument("--readme", action="store_true",
                        help="also write the table into README.md (between its bench markers)")
    args = parser.parse_args(argv)
    try:
        import casadi  # noqa: F401 (checked before anything runs)
    except ImportError:
        print(MISSING_CASADI, file=sys.stderr)
        return 2
    repeats = 3 if args.quick else 7
    results = {**run_facts(), "quick": args.quick}
    with tempfile.TemporaryDirectory(prefix="swingup-bench-") as tmp:
        work = Path(tmp)
        one = planning_case(["model=parametric", "demo=one_pump"], work)
        two = planning_case(["model=parametric", "demo=two_pump"], work)
        local = planning_case(["model=nonparametric", "demo=one_pump"], work)
        parts: list[Callable[[], dict]] = [
            lambda: bench_parametric(one, "one_pump", repeats),
            lambda: bench_parametric(two, "two_pump", repeats),
            lambda: bench_nonparametric(local, one, repeats),
            lambda: bench_executor(one, our_plan(one), repeats),
            lambda: bench_horizons(one, (75, 150) if args.quick else (75, 150, 300), repeats),
            lambda: bench_lwr((1000, 10000) if args.quick else (1000, 10000, 100000), 75),
            lambda: bench_imports(1 if args.quick else 3),
            lambda: bench_jobs(work, 1 if args.quick else 3, args.quick),
        ]
        if not args.quick:
            parts.append(lambda: bench_dvc(work))
        for measure in progress(parts, "bench parts"):
            results.update(measure())
        if not args.quick:
            results["dvc_repro_overhead_ratio"] = (
                (results["dvc_repro_s"] - results["dvc_floor_s"]) / results["default_job_s"])
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(results, indent=2) + "\n")
    print(f"{results['date']}, {results['machine']}, commit {results['commit']}"
          f"{' (quick)' if args.quick else ''}")
    print(table(results))
    print(f"-> {args.output}")
    if args.readme:
        update_readme(PROJECT_ROOT / "README.md", readme_section(results))
        print(f"-> {PROJECT_ROOT / 'README.md'}")
    return 0
