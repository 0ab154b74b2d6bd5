"""The robustness study (`python -m pipeline.robustness`): the learner over many drawn plants.

Beyond the paper (issue 7): the paper's robot had one pendulum; how often does learning from
demonstration succeed on another? N plants are drawn from ranges around each learner
configuration's robot (conf/robustness.yaml: pendulum length, tip mass, dry friction, servo
lag, vision delay and noise), deterministically from the study's seed, and on each plant

- every learner configuration (`learners`: Hydra overrides of conf/config.yaml; by default
  the default configuration, the paper's own choices, and Eq. 1 on the encoders always) runs
  its trial loop (§6) with `trials` real trials;
- the model-free baseline, the cross-entropy method on the planner's spline knots
  (`pipeline.cem`), gets the same budget, and a larger one (`large`) on the first plants.

The balancing demonstration (§5, "recorded with the robot's pendulum") is recorded with each
drawn pendulum's effective length; everything the robot's designer set a priori (the
estimator's idealised pendulum, §3, which the default calibrates only where the trials
contradict it; the capture region and the balance weights, §5) stays.
Writes `robustness.json` (the study's config, every plant's drawn parameters and each method's
trials) and `robustness.md` with `robustness.png` into `--out` (default outputs/robustness),
built in a staging folder and moved into place whole. OVERRIDEs are Hydra overrides of
conf/robustness.yaml, e.g. `plants=10 n_jobs=2`; a bad value stops with one line, exit 2.
"""

from __future__ import annotations

import statistics
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pipeline import atomic
from pipeline.config import Config, RobustnessConfig
from pipeline.machine import run_line
from pipeline.plants import Plant, apply_plant, draw_plants
from pipeline.report.markdown import table as markdown_table
from pipeline.study import CEM, LARGE, Task, baseline_budget, run_header, run_tasks, write_study


def tasks(study: RobustnessConfig, configs: dict[str, Config], plants: list[Plant]) -> list[Task]:
    """Every (plant, method) of the study, the long baseline runs first (the pool's balance)."""
    baseline = next(iter(configs.values()))
    large, small = baseline_budget(study, large=True), baseline_budget(study)
    return ([Task(p, LARGE, baseline, large) for p in plants[: study.large.plants]]
            + [Task(p, CEM, baseline, small) for p in plants]
            + [Task(p, name, config) for p in plants for name, config in configs.items()])


def run_study(study: RobustnessConfig, configs: dict[str, Config]) -> dict:
    """Every method on every plant, in parallel over a process pool; the study's results."""
    plants = draw_plants(study)
    todo = tasks(study, configs, plants)
    results, wall = run_tasks(todo, study.n_jobs, "robustness jobs")
    by_plant: dict[int, dict] = {p.index: {} for p in plants}
    for task, result in zip(todo, results, strict=True):
        by_plant[task.plant.index][task.method] = result
    methods = [*configs, CEM] + ([LARGE] if study.large.plants else [])
    return {
        **run_header(study, wall), "methods": methods,
        "budgets": {m: study.large.trials if m == LARGE else study.trials for m in methods},
        "plants": [{"index": p.index, "seed": p.seed, "parameters": p.parameters(),
                    "robot": _robot_values(apply_plant(next(iter(configs.values())), p)),
                    "methods": by_plant[p.index]} for p in plants],
    }


def _robot_values(config: Config) -> dict[str, float]:
    """The plant's physical values as the robot config carries them."""
    r = config.robot
    return {"rod_length_m": r.pendulum.rod_length_m, "tip_mass_kg": r.pendulum.tip_mass_kg,
            "effective_length_m": r.pendulum.effective_length_m,
            "frictionloss_nm": r.pendulum.frictionloss_nm, "servo_lag_s": r.servo.lag_s,
            "vision_delay_s": r.vision.delay_s, "angle_noise_rad": r.vision.angle_noise_rad,
            "position_noise_m": r.vision.position_noise_m}


# ---------------------------------------------------------------------------------------------
# Numbers


def outcomes(results: dict, method: str) -> list[int | None]:
    """Trials to success of a method on every plant it ran on (None: no success)."""
    return [p["methods"][method]["trials_to_success"] for p in results["plants"]
            if method in p["methods"]]


def success_by_trial(values: list[int | None], budget: int) -> list[float]:
    """The fraction of plants succeeded by trial 1 .. budget."""
    return [sum(v is not None and v <= k for v in values) / len(values)
            for k in range(1, budget + 1)]


def method_summary(values: list[int | None], budget: int) -> dict:
    """Success rate within the budget, median and distribution of trials to success."""
    known = [v for v in values if v is not None]
    return {"plants": len(values), "succeeded": len(known),
            "success_rate": len(known) / len(values),
            "median_trials_to_success": statistics.median(known) if known else None,
            "trials_to_success_counts": {str(k): known.count(k) for k in sorted(set(known))},
            "success_by_trial": success_by_trial(values, budget)}


def summaries(results: dict) -> dict[str, dict]:
    """`method_summary` of every method, and of each method on the large budget's plants."""
    study = results["study"]
    out = {m: method_summary(outcomes(results, m), results["budgets"][m])
           for m in results["methods"]}
    subset = min(study["large"]["plants"], study["plants"])
    if subset:
        for m in results["methods"]:
            if m != LARGE:
                out[f"{m} (first {subset})"] = method_summary(outcomes(results, m)[:subset],
                                                              results["budgets"][m])
    return out


# ---------------------------------------------------------------------------------------------
# Report


def _label(method: str, budget: int) -> str:
    """A method's name for tables and legends."""
    return f"CEM, no model ({budget} trials)" if method in (CEM, LARGE) else f"learner: {method}"


# Issue 7's target for the default configuration: this share of the plants within the budget.
TARGET_RATE = 0.95


def figure(results: dict, path: Path) -> None:
    """Success rate against trials (all methods) and the trials-to-success histogram."""
    fig = Figure(figsize=(11.0, 4.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax_rate, ax_hist = fig.subplots(1, 2)
    budget = results["study"]["trials"]
    small = [m for m in results["methods"] if m != LARGE]
    for m in results["methods"]:
        values = outcomes(results, m)
        curve = success_by_trial(values, results["budgets"][m])
        ax_rate.step(range(1, len(curve) + 1), curve, where="post", linewidth=1.6,
                     label=f"{_label(m, results['budgets'][m])}, {len(values)} plants")
    ax_rate.set_xscale("log")
    ax_rate.axvline(budget, color="0.6", linewidth=0.8, linestyle=":")
    ax_rate.hlines(TARGET_RATE, 1, budget, color="0.3", linewidth=0.8, linestyle="--",
                   label=f"target: {TARGET_RATE:.0%} within {budget} trials")
    ax_rate.set_xlabel("trial (log scale; dotted: the learner's budget)")
    ax_rate.set_ylabel("fraction of plants succeeded by this trial")
    ax_rate.set_ylim(-0.02, 1.02)
    ax_rate.legend(fontsize=8, loc="upper right")  # the learners reach the upper left
    width = 0.8 / len(small)
    for i, m in enumerate(small):
        values = outcomes(results, m)
        counts = [sum(v == k for v in values) for k in range(1, budget + 1)]
        counts.append(sum(v is None for v in values))
        ax_hist.bar(np.arange(1, budget + 2) + (i - (len(small) - 1) / 2) * width, counts,
                    width=width, label=_label(m, budget))
    ax_hist.set_xticks(range(1, budget + 2), [*map(str, range(1, budget + 1)), "none"])
    ax_hist.set_xlabel(f"trial of first success (none: not within {budget})")
    ax_hist.set_ylabel("plants")
    ax_hist.legend(fontsize=8)
    atomic.atomic_write(path, lambda handle: fig.savefig(handle, format="png", dpi=110))


def summary_table(results: dict) -> str:
    """The methods' success rates and trials-to-success distributions, in Markdown."""
    rows = []
    for name, s in summaries(results).items():
        method = name.split(" (first")[0]
        budget = results["budgets"][method]
        counts = ", ".join(f"{k}: {n}" for k, n in s["trials_to_success_counts"].items())
        median = s["median_trials_to_success"]
        rows.append([_label(method, budget) + name[len(method):], str(s["plants"]),
                     f"{s['succeeded']} ({100 * s['success_rate']:.0f}%)",
                     "–" if median is None else f"{median:g}", counts or "–"])
    return markdown_table(["method", "plants", "succeeded within its budget", "median trial",
                           "trials to success (trial: plants)"], rows)


def failures_table(results: dict) -> str:
    """The plants some learner configuration did not succeed on, with their parameters."""
    learners = [m for m in results["methods"] if m not in (CEM, LARGE)]
    names = list(results["plants"][0]["parameters"])
    rows = []
    for p in results["plants"]:
        failed = [m for m in learners if p["methods"][m]["trials_to_success"] is None]
        if not failed:
            continue
        last = {m: p["methods"][m]["trials"][-1]["outcome"] for m in failed}
        rows.append([str(p["index"]), str(p["seed"]),
                     *(f"{p['parameters'][n]:.3g}" for n in names),
                     ", ".join(f"{m}: {o}" for m, o in last.items())])
    if not rows:
        return "Every learner configuration succeeded on every plant."
    return markdown_table(["plant", "seed", *names, "failed (last outcome)"], rows)


def markdown(results: dict) -> str:
    """robustness.md: what was run, the table, the figure, the plants the learner failed on."""
    study = results["study"]
    ranges = ", ".join(f"{name} {low:g}-{high:g}" for name, (low, high)
                       in study["ranges"].items())
    learners = "; ".join(f"`{name}`: {' '.join(o) or '(the default configuration)'}"
                         for name, o in study["learners"].items())
    return "\n\n".join([
        "# Robustness over drawn plants",
        f"{study['plants']} plants drawn with seed {study['seed']} (uniform: {ranges}); "
        f"{study['trials']} real trials per plant and method. Learner configurations: "
        f"{learners}. Baseline: the cross-entropy method on the planner's spline knots from "
        f"the demonstration's knots, no model (population {study['cem']['population']}, "
        f"{study['cem']['elites']} elites, initial spread {study['cem']['sigma_m_s2']:g} m/s²; "
        f"with {study['large']['trials']} trials, population {study['large']['population']} "
        f"and {study['large']['elites']} elites, on the first "
        f"{min(study['large']['plants'], study['plants'])} plants).",
        run_line(results),
        summary_table(results),
        "![Success rate against trials, and trials to success](robustness.png)",
        "## Plants a learner configuration failed on",
        failures_table(results),
    ]) + "\n"


def write_outputs(results: dict, out: Path) -> None:
    """robustness.json (with the summaries), robustness.md and robustness.png in `out`."""
    write_study(out, "robustness", {**results, "summary": summaries(results)}, figure,
                markdown(results))
