"""The benchmark's Markdown table, and the README's copy of it."""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path

from pipeline import atomic
from pipeline.machine import describe, machine
from pipeline.project import project_commit

TABLE = (  # key, label, unit, target
    ("plan_parametric_one_pump_ms", "plan, parametric, one-pump", "ms", None),
    ("ipopt_parametric_one_pump_ms", "CasADi/IPOPT multiple shooting, one-pump", "ms", None),
    ("plan_vs_ipopt_time_ratio", "plan / IPOPT time, one-pump", "", "<= 1.0"),
    ("plan_vs_ipopt_cost_ratio", "plan / IPOPT cost, one-pump", "", "<= 1.01"),
    ("plan_parametric_two_pump_ms", "plan, parametric, two-pump", "ms", None),
    ("ipopt_parametric_two_pump_ms", "CasADi/IPOPT multiple shooting, two-pump", "ms", None),
    ("plan_vs_ipopt_time_ratio_two_pump", "plan / IPOPT time, two-pump", "", "<= 1.0"),
    ("plan_vs_ipopt_cost_ratio_two_pump", "plan / IPOPT cost, two-pump", "", "<= 1.01"),
    ("plan_nonparametric_one_pump_ms", "plan, nonparametric, one-pump", "ms", "< 100"),
    ("plan_nonparametric_vs_parametric_ratio", "plan, nonparametric / parametric, one-pump", "",
     "<= 3"),
    ("executor_frames_per_s", "executor", "frames/s", None),
    ("mj_step_steps_per_s", "bare mj_step", "steps/s", None),
    ("executor_vs_mj_step_ratio", "executor / mj_step physics steps per s", "", ">= 0.3"),
    ("default_job_s", "one default job, tracking on", "s", "< 10"),
    ("default_job_untracked_s", "one default job, tracking off", "s", None),
    ("default_job_compute_s", "its learning compute (fit, plan, execute, evaluate)", "s", None),
    ("default_job_overhead_ratio", "job (tracking off) / its compute", "", "<= 2.5"),
    ("tracking_cost_ratio", "job tracking on / off", "", "<= 1.5"),
    ("default_job_peak_mb", "peak memory of a job", "MB", None),
    ("dvc_repro_s", "`dvc repro -f` of the default pipeline", "s", None),
    ("dvc_floor_s", "`dvc repro -f` of as many no-op stages", "s", None),
    ("dvc_repro_overhead_ratio", "(dvc repro - no-op floor) / default job", "", "<= 3.5"),
    ("sweep8_s", "8-job sweep, joblib, 2 workers", "s", "< 60"),
    ("sweep8_vs_jobs_ratio", "sweep / (8 default jobs / 2 workers)", "", "<= 1.2"),
    ("import_max_s", "slowest stage entry point import", "s", "< 1.5"),
    ("plan_ms_horizon_75", "plan, horizon 75 frames", "ms", None),
    ("plan_ms_horizon_150", "plan, horizon 150 frames", "ms", None),
    ("plan_ms_horizon_300", "plan, horizon 300 frames", "ms", None),
    ("plan_time_horizon_exponent", "plan time ~ horizon^b", "b", "~1"),
    ("plan_time_per_evaluation_horizon_exponent", "plan time per evaluation ~ horizon^b", "b",
     "~1"),
    ("ipopt_time_horizon_exponent", "IPOPT time ~ horizon^b", "b", None),
    ("lwr_query_ms_1k", "LWR query, 1k points", "ms", None),
    ("lwr_query_ms_10k", "LWR query, 10k points", "ms", None),
    ("lwr_query_ms_100k", "LWR query, 100k points", "ms", None),
    ("lwr_query_size_exponent", "LWR query time ~ size^b", "b", "< 1"),
    ("lwr_fixed_bandwidth_query_size_exponent", "same, bandwidth fixed at the 1k one", "b",
     None),
)


def table(results: dict) -> str:
    """The benchmark as a Markdown table (key, value, target)."""
    lines = ["| measure | value | target |", "|---|---|---|"]
    for key, label, unit, target in TABLE:
        value = results.get(key)
        if value is None:
            continue
        shown = f"{value:.3g}" if abs(value) < 1000 else f"{value:,.0f}"
        lines.append(f"| {label} (`{key}`) | {shown} {unit} | {target or ''} |")
    return "\n".join(lines)


README_BEGIN, README_END = "<!-- bench:begin -->", "<!-- bench:end -->"


def readme_section(results: dict) -> str:
    """The README's speed table: the run's commit, date and machine, then `table`."""
    quick = " (--quick)" if results.get("quick") else ""
    return (f"`python -m pipeline.bench`{quick} at commit `{results['commit']}`, "
            f"{results['date']}, on {results['machine']}, bare `mj_step` "
            f"{results['mj_step_steps_per_s']:,.0f} steps/s:\n\n{table(results)}")


def update_readme(readme: Path, section: str) -> None:
    """Replace what stands between the README's bench markers with `section`."""
    text = readme.read_text()
    begin, end = text.index(README_BEGIN) + len(README_BEGIN), text.index(README_END)
    atomic.write_text(readme, f"{text[:begin]}\n{section}\n{text[end:]}")


def run_facts() -> dict:
    """Date, machine and commit of a benchmark run."""
    facts = machine()
    return {"date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"), "cores": facts["cores"],
            "machine": describe(facts), "machine_facts": facts, "commit": project_commit(),
            "python": facts["python"]}
