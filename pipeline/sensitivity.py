"""The sensitivity benchmark (`python -m pipeline.robustness mode=sensitivity`, issue 11).

In the style of RealAIGym's robustness leaderboard: each criterion varies one plant parameter
over its values (conf/robustness.yaml `sensitivity.values`: rod length, tip mass, dry
friction, damping, hand mass, servo lag, vision delay, vision noise, and a disturbance, a kick
on the balancing pendulum's angular velocity), every other parameter nominal, while the learner
keeps its nominal assumptions (`apply_plant` changes the robot, not the estimator's pendulum,
the balance weights or the servo's feed-forward mass). On every value and job seed the first
learner configuration (`learners`) and the model-free baseline (the 8-trial CEM of the draws
mode) each get `trials` real trials; a criterion's success fraction is the share of its
(value, seed) jobs that succeeded, the score the mean over the criteria. Writes
`sensitivity.json`, `sensitivity.md` and `sensitivity.png` into the output folder, built in a
staging folder and moved into place whole.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pipeline import atomic
from pipeline.config import Config, RobustnessConfig
from pipeline.machine import run_line
from pipeline.plants import Plant
from pipeline.report import table as markdown_table
from pipeline.study import CEM, Task, baseline_budget, run_header, run_tasks, write_study

# Issue 11's target for the default learner's score.
TARGET_SCORE = 0.9
DISTURBANCE = "kick_rad_s"  # the criterion that pushes the successful trial while it balances
# What each criterion varies, for the report.
DESCRIPTIONS = {
    "length_scale": "rod length (× robot's)", "tip_mass_scale": "tip mass (×)",
    "friction_scale": "hinge dry friction (×)", "damping_scale": "hinge viscous damping (×)",
    "hand_mass_scale": "hand mass (×; the servo's feed-forward keeps 1)",
    "servo_lag_s": "servo lag (s)", "vision_delay_s": "vision delay (s)",
    "vision_noise_scale": "vision noise, angle and position (×)",
    "kick_rad_s": "disturbance: kick on θ̇ while balancing (rad/s)",
}


def nominal_plant(config: Config, seed: int, kick_at_s: float) -> Plant:
    """The learner configuration's own robot as a plant: every scale 1, its lag and delay."""
    robot = config.robot
    return Plant(index=-1, seed=seed, length_scale=1.0, tip_mass_scale=1.0, friction_scale=1.0,
                 servo_lag_s=robot.servo.lag_s, vision_delay_s=robot.vision.delay_s,
                 vision_noise_scale=1.0, kick_at_s=kick_at_s)


def one_at_a_time(study: RobustnessConfig, config: Config) -> list[tuple[str, float, Plant]]:
    """(criterion, value, plant) of every job: the nominal plant with that one value changed,
    for each value of each criterion and each job seed (study seed, seed + 1, ...)."""
    s = study.sensitivity
    jobs = []
    for criterion, values in s.values.as_items():
        for value in values:
            for seed in range(study.seed, study.seed + s.seeds):
                plant = dataclasses.replace(nominal_plant(config, seed, s.kick_at_s),
                                            index=len(jobs), **{criterion: value})
                jobs.append((criterion, value, plant))
    return jobs


def run_benchmark(study: RobustnessConfig, configs: dict[str, Config], out: Path) -> dict:
    """Run the benchmark for the first learner configuration and the baseline, write its
    files into `out`, print the score; the results."""
    learner, config = next(iter(configs.items()))
    small = baseline_budget(study)
    jobs = one_at_a_time(study, config)
    # The baseline's jobs first: they take longer, and the pool ends more evenly.
    todo = ([Task(plant, CEM, config, small) for _, _, plant in jobs]
            + [Task(plant, learner, config) for _, _, plant in jobs])
    outcomes, wall = run_tasks(todo, study.n_jobs, "sensitivity jobs")
    by_job: list[dict] = [{} for _ in jobs]
    for task, result in zip(todo, outcomes, strict=True):
        by_job[task.plant.index][task.method] = result
    results = {
        **run_header(study, wall), "learner": learner,
        "methods": [learner, CEM],
        "jobs": [{"criterion": criterion, "value": value, "seed": plant.seed,
                  "plant": dataclasses.asdict(plant), "methods": by_job[plant.index]}
                 for criterion, value, plant in jobs],
    }
    results["summary"] = summary(results)
    write_outputs(results, out)
    for method, s in results["summary"].items():
        fractions = ", ".join(f"{k} {v:.2f}" for k, v in s["fractions"].items())
        print(f"{method}: score {s['score']:.3f} ({fractions})")
    print(f"{wall:.0f} s -> {out / 'sensitivity.md'}")
    return results


def trials_to_success(job: dict, method: str) -> int | None:
    """A job's trials to success by its criterion (None: none within the budget); for the
    disturbance, only if the successful trial, pushed, was still balanced at its end."""
    run = job["methods"][method]
    if job["criterion"] == DISTURBANCE and not run["disturbed_balanced_at_end"]:
        return None
    return run["trials_to_success"]


def summary(results: dict) -> dict[str, dict]:
    """Per method: each criterion's success fraction (within the budget) and their mean."""
    out = {}
    for method in results["methods"]:
        hits: dict[str, list[bool]] = {}
        for job in results["jobs"]:
            hits.setdefault(job["criterion"], []).append(
                trials_to_success(job, method) is not None)
        fractions = {k: sum(v) / len(v) for k, v in hits.items()}
        out[method] = {"fractions": fractions, "score": float(np.mean(list(fractions.values())))}
    return out


def _label(results: dict, method: str) -> str:
    """A method's name for tables and legends."""
    budget = results["study"]["trials"]
    return f"CEM, no model ({budget} trials)" if method == CEM else f"learner: {method}"


def figure(results: dict, path: Path) -> None:
    """Bars: each criterion's success fraction, the learner beside the baseline."""
    fig = Figure(figsize=(10.0, 4.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    methods, s = results["methods"], results["summary"]
    criteria = list(s[methods[0]]["fractions"])
    width = 0.8 / len(methods)
    for i, m in enumerate(methods):
        ax.bar(np.arange(len(criteria)) + (i - (len(methods) - 1) / 2) * width,
               [s[m]["fractions"][c] for c in criteria], width=width,
               label=f"{_label(results, m)}: score {s[m]['score']:.2f}")
    ax.axhline(TARGET_SCORE, color="0.3", linewidth=0.8, linestyle="--",
               label=f"target score {TARGET_SCORE:g}")
    ax.set_xticks(range(len(criteria)), criteria, rotation=20, fontsize=8)
    ax.set_ylabel("success fraction (values × seeds)")
    ax.set_ylim(0, 1.3)  # the legend's row above the bars
    ax.set_yticks(np.linspace(0, 1, 6))
    ax.legend(fontsize=8, loc="upper center", ncols=len(methods) + 1)
    atomic.atomic_write(path, lambda handle: fig.savefig(handle, format="png", dpi=110))


def _trials(job: dict, method: str) -> str:
    """A job's trials to success ("–": none within the budget)."""
    value = trials_to_success(job, method)
    return "–" if value is None else str(value)


def jobs_table(results: dict) -> str:
    """Criterion × value → trials to success per seed, the learner's and the baseline's."""
    rows: dict[tuple[str, float], list[dict]] = {}
    for job in results["jobs"]:
        rows.setdefault((job["criterion"], job["value"]), []).append(job)
    return markdown_table(
        ["criterion", "value", *(f"{_label(results, m)}, trials by seed"
                                 for m in results["methods"])],
        [[criterion, f"{value:g}", *(" ".join(_trials(j, m) for j in jobs)
                                     for m in results["methods"])]
         for (criterion, value), jobs in rows.items()])


def markdown(results: dict) -> str:
    """sensitivity.md: what was run, the scores, the fractions, the figure, every job."""
    study, s, methods = results["study"], results["summary"], results["methods"]
    seeds = study["sensitivity"]["seeds"]
    criteria = list(s[methods[0]]["fractions"])
    fractions = markdown_table(
        ["criterion", "varies", *(_label(results, m) for m in methods)],
        [[c, DESCRIPTIONS[c], *(f"{s[m]['fractions'][c]:.2f}" for m in methods)]
         for c in criteria]
        + [["**score**", "mean of the criteria", *(f"**{s[m]['score']:.3f}**" for m in methods)]])
    return "\n\n".join([
        "# Sensitivity benchmark",
        f"One plant parameter varied at a time around the robot of learner configuration "
        f"`{results['learner']}`, every other one nominal, the learner keeping its nominal "
        f"assumptions; {seeds} job seed(s) from {study['seed']} on every value, "
        f"{study['trials']} real trials per job and method. The disturbance kicks the "
        f"balancing pendulum's θ̇ {study['sensitivity']['kick_at_s']:g} s after the balance "
        f"controller took over. Success: a trial within the budget balanced for the learner's "
        f"`success.hold_s` (its own criterion); for the disturbance, the method learns on "
        f"the nominal robot and its successful trial is run again with the kick (the same "
        f"plan, balance policy and noise), which must still be balanced at its end (never a "
        f"quarter turn from upright after the take-over, and over its last second within "
        f"`success.angle_rad`, the hand off the limit); a criterion's fraction is "
        f"over its values and seeds, the score their mean "
        f"(target for the default learner: {TARGET_SCORE:g}).",
        run_line(results),
        fractions,
        "![Success fraction per criterion, learner and baseline](sensitivity.png)",
        "## Trials to success (–: none within the budget)",
        jobs_table(results),
    ]) + "\n"


def write_outputs(results: dict, out: Path) -> None:
    """sensitivity.json, sensitivity.md and sensitivity.png in `out`."""
    write_study(out, "sensitivity", results, figure, markdown(results))
