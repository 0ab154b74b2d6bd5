"""What the robustness study and the sensitivity benchmark share: a method's run on one plant
(`Task`: a learner configuration's trial loop, or the model-free baseline), the process pool
that runs them, the baseline's budgets, and the header of a study's results."""

from __future__ import annotations

import dataclasses
import os
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

from joblib import Parallel, delayed

from pipeline import atomic, io
from pipeline.cem import CemSettings, cem_search
from pipeline.config import Config, RobustnessConfig, compose
from pipeline.machine import machine
from pipeline.plants import Plant, apply_plant, draw_plants
from pipeline.progress import progress
from pipeline.project import code_digest, project_commit
from pipeline.steps import layout
from pipeline.steps.execute import execute
from pipeline.steps.loop import run_trials
from stages.errors import InputError
from stages.evaluate.evaluation import balanced_at_end
from stages.robot import DisturbanceSettings

CEM = "cem"  # the baseline with the learner's budget
LARGE = "cem_large"  # and with the larger one


def learner_configs(study: RobustnessConfig) -> dict[str, Config]:
    """Each learner configuration composed and validated (tracking off, `trials` trials)."""
    configs = {}
    for name, overrides in study.learners.items():
        if name in (CEM, LARGE):
            raise InputError(f"config learners.{name}: the name is the baseline's, expected "
                             "another")
        try:
            config = compose(["tracking=off", *overrides, f"trials.max={study.trials}"])
            apply_plant(config, draw_plants(study)[0])
        except InputError as error:
            raise InputError(f"config learners.{name}: {error}") from None
        configs[name] = config
    return configs


@dataclass(frozen=True)
class Task:
    """One method on one plant: a learner configuration, or the baseline with a budget."""

    plant: Plant
    method: str
    config: Config
    cem: CemSettings | None = None  # the baseline's budget and sizes; None for a learner


def run_task(task: Task) -> dict:
    """Run one method on one plant in a temporary folder; its trials to success and trials
    (and with the plant's kick whether the successful trial withstands it, `learn`)."""
    config = apply_plant(task.config, task.plant)
    with tempfile.TemporaryDirectory(prefix="swingup-robustness-") as folder:
        disturbance = task.plant.disturbance()
        if task.cem is not None:
            result = cem_search(config, Path(folder), task.cem, disturbance)
        else:
            result = learn(config, Path(folder), disturbance)
    if disturbance is not None:
        result.setdefault("disturbed_balanced_at_end", None)  # None: no success to push
    return result


def learn(config: Config, job: Path, disturbance: DisturbanceSettings | None) -> dict:
    """The learner's trials in `job`; with a `disturbance`, its successful trial run once
    more with it (`disturbed_balanced_at_end`: still balanced at the end)."""
    summary = run_trials(config, job)
    keys = ("trial", "kind", "success", "outcome", "max_height", "alpha1", "alpha2",
            "delta_theta", "c")
    result = {"trials_to_success": summary["trials_to_success"],
              "trials": [{k: t[k] for k in keys} for t in summary["trials"]]}
    k = summary["trials_to_success"]
    if disturbance is not None and k is not None:
        # The execute step again on the successful trial's plan, balance policy, estimator
        # and noise: only the kicks differ (its record is replaced; the job is temporary).
        pushed = dataclasses.replace(config, robot=dataclasses.replace(
            config.robot, disturbance=disturbance))
        execute(pushed, job, k)
        record = io.load_record(job / layout.record(k))
        result["disturbed_balanced_at_end"] = balanced_at_end(record, config.success.angle_rad)
    return result


def baseline_budget(study: RobustnessConfig, large: bool = False) -> CemSettings:
    """The baseline's budget and sizes: the learner's trials (`cem`), or the larger `large`."""
    c = study.cem
    if large:
        return CemSettings(study.large.trials, study.large.population, study.large.elites,
                           c.sigma_m_s2, c.std_smoothing)
    return CemSettings(study.trials, c.population, c.elites, c.sigma_m_s2, c.std_smoothing)


def workers(n_jobs: int) -> int:
    """The number of worker processes (-1: one per core)."""
    return (os.cpu_count() or 1) if n_jobs == -1 else n_jobs


def run_tasks(todo: list[Task], n_jobs: int, description: str) -> tuple[list[dict], float]:
    """Every task's result, in order, over a process pool with a progress bar; the wall time."""
    begin = time.perf_counter()
    # joblib's generator yields the results in order as they come: the bar moves as jobs end.
    pending = Parallel(n_jobs=workers(n_jobs), return_as="generator")(
        delayed(run_task)(t) for t in todo)
    results = list(progress(pending, description, total=len(todo)))
    return results, time.perf_counter() - begin


def write_study(out: Path, name: str, results: dict, figure: Callable[[dict, Path], None],
                text: str) -> None:
    """A study's NAME.json (`results`), NAME.png (`figure` of them) and NAME.md (`text`) in
    `out`, built in a staging folder and replacing `out` whole."""
    with atomic.replaced_folder(out) as staging:
        io.write_json(staging / f"{name}.json", results)
        figure(results, staging / f"{name}.png")
        atomic.write_text(staging / f"{name}.md", text)


def run_header(study: RobustnessConfig, wall_s: float) -> dict:
    """What a study's results begin with: when, at which commit, on which machine and code,
    on how many workers, for how long, and the study's config."""
    return {"date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"), "commit": project_commit(),
            "machine": machine(), "code_digest": code_digest(), "workers": workers(study.n_jobs),
            "wall_time_s": wall_s, "study": study.as_dict()}
