"""`python -m pipeline.report SOURCE --out DIR`: our numbers beside the paper's, in Markdown.

SOURCE is a folder of job directories (searched recursively for `summary.json`) or the name of
an MLflow experiment (its parent runs' `summary.json` and learning figure artifacts). The
report (`DIR/report.md` with PNG images) has:

- trials to success per configuration over the seeds run (median and range), with a figure;
- the paper's claims (Atkeson & Schaal 1997, §6.1-6.3, Table 1, Figures 5-10) beside ours, the
  difference stated;
- the Table 1 analogue (a1, a2, Δθ per trial) of the parametric two-pump runs with Δθ search;
- the learning figures (Figures 5-10) of one representative job per configuration the paper
  shows: the seed whose trials to success is the configuration's median.

A configuration is a job's config without its seed and tracking settings; configurations are
named by their robot, demo, model and adjustment, plus any other setting that varies among the
jobs. The report is built in a staging folder and moved into place whole.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import statistics
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import date
from pathlib import Path

from pipeline import io
from pipeline.config import PROJECT_ROOT, project_commit
from pipeline.errors import exit_on_input_error
from stages.vocabulary import InputError

CHOICES = ("robot.name", "demo.name", "model.kind", "adjust.strategy")
IGNORED = ("seed", "tracking.")  # not part of a configuration
ADJUST_ORDER = {"none": 0, "delta_theta": 1, "c": 2, "terminal_velocity": 3, "auto": 4}
# How the report names the task parameters (§6.3; the terminal velocity shift in rad/s).
PARAMETER_SYMBOLS = {"delta_theta": "Δθ", "terminal_velocity": "Δω", "c": "c"}

# Table 1 of the paper: parametric model, two-pump demonstration, Δθ search from trial 4.
PAPER_TABLE_1 = {1: (None, None, None), 2: (0.0063, 0.5546, 0.0), 3: (0.0082, 0.5631, 0.0),
                 4: (0.0085, 0.5651, 0.5), 5: (0.0083, 0.5680, 0.7)}


@dataclass
class Job:
    """One finished job: its summary.json and its learning figure, if any."""

    summary: dict
    figure: Path | None
    flat: dict = field(init=False)

    def __post_init__(self) -> None:
        """Flatten the config once (dot keys, as MLflow params) for grouping and selection."""
        from pipeline.tracking import flatten

        self.flat = dict(flatten(self.summary["config"]))

    @property
    def seed(self) -> int:
        """The job's seed."""
        return int(self.summary["config"]["seed"])

    @property
    def trials_to_success(self) -> int | None:
        """The trial that succeeded, None if none did."""
        return self.summary.get("trials_to_success")

    def trial(self, k: int) -> dict | None:
        """Trial k's entry of the summary, None if it did not run."""
        return next((t for t in self.summary["trials"] if t["trial"] == k), None)


@dataclass
class Configuration:
    """The jobs of one configuration (all settings but the seed), one per seed."""

    key: tuple
    label: str
    choices: dict
    jobs: list[Job]
    differences: dict = field(default_factory=dict)  # settings that set this variant apart

    @property
    def max_trials(self) -> int:
        """trials.max of the configuration."""
        return int(self.jobs[0].summary["config"]["trials"]["max"])

    def outcomes(self) -> list[int | None]:
        """Trials to success per job, in seed order (None: no success)."""
        return [j.trials_to_success for j in self.jobs]

    def median(self) -> float | None:
        """Median trials to success over the seeds, failures counted as never (None)."""
        values = [math.inf if v is None else v for v in self.outcomes()]
        middle = statistics.median(values)
        return None if math.isinf(middle) else float(middle)

    def representative(self) -> Job:
        """The job whose trials to success is nearest the median (lowest seed on ties)."""
        middle = self.median()

        def distance(job: Job) -> float:
            value = math.inf if job.trials_to_success is None else job.trials_to_success
            if middle is None:
                return 0.0 if math.isinf(value) else 1.0
            return abs(value - middle)

        return min(self.jobs, key=lambda job: (distance(job), job.seed))


# ---------------------------------------------------------------------------------------------
# Reading jobs


def job_at(folder: Path) -> Job:
    """The finished job in `folder` (its summary.json and figures/learning.png)."""
    path = Path(folder) / "summary.json"
    try:
        summary = io.read_json(path)
    except (OSError, ValueError) as error:
        raise InputError(f"{path}: not a readable summary.json ({error})") from None
    if not isinstance(summary, dict) or "config" not in summary or "trials" not in summary:
        raise InputError(f"{path}: not a job summary (expected keys config and trials)")
    figure = path.parent / "figures" / "learning.png"
    return Job(summary, figure if figure.exists() else None)


def jobs_from_folder(folder: Path) -> list[Job]:
    """Every finished job below `folder` (a `summary.json`; staging folders are skipped)."""
    return [job_at(path.parent) for path in sorted(Path(folder).rglob("summary.json"))
            if not any(part.startswith(".") for part in path.relative_to(folder).parts)]


def jobs_from_mlflow(experiment: str, uri: str, download_to: Path) -> list[Job]:
    """Every FINISHED parent run of an MLflow experiment, its artifacts downloaded."""
    from mlflow import MlflowClient
    from mlflow.artifacts import download_artifacts

    from pipeline.tracking import sqlite_path

    store = sqlite_path(uri)
    if store is not None and not store.exists():  # MLflow would create an empty store
        raise InputError(f"{experiment}: neither a folder nor an MLflow experiment (no MLflow "
                         f"store at {store})")
    os.environ.setdefault("MLFLOW_ENABLE_ARTIFACTS_PROGRESS_BAR", "false")  # a bar per file
    client = MlflowClient(tracking_uri=uri)
    found = client.get_experiment_by_name(experiment)
    if found is None or found.lifecycle_stage != "active":
        raise InputError(f"{experiment}: neither a folder nor an MLflow experiment in {uri}")
    # Oldest first: where a config and seed ran twice, the newest run wins (see `group`).
    runs = client.search_runs([found.experiment_id], "attributes.status = 'FINISHED'",
                              max_results=50000, order_by=["attributes.start_time ASC"])
    jobs = []
    for run in runs:
        if "mlflow.parentRunId" in run.data.tags:
            continue
        target = download_to / run.info.run_id
        target.mkdir(parents=True)
        try:
            summary_path = Path(download_artifacts(run_id=run.info.run_id,
                                                   artifact_path="summary.json",
                                                   dst_path=str(target), tracking_uri=uri))
        except Exception:  # noqa: BLE001 - a run without its summary is not a finished job
            continue
        try:
            figure = Path(download_artifacts(run_id=run.info.run_id,
                                             artifact_path="figures/learning.png",
                                             dst_path=str(target), tracking_uri=uri))
        except Exception:  # noqa: BLE001 - the figure is optional
            figure = None
        jobs.append(Job(io.read_json(summary_path), figure))
    return jobs


def load_jobs(source: str, uri: str | None, download_to: Path) -> list[Job]:
    """The jobs of SOURCE: a folder, else an MLflow experiment of that name."""
    folder = Path(source)
    if folder.is_dir():
        jobs = jobs_from_folder(folder)
        where = f"{folder}: no summary.json below it (expected job folders)"
    else:
        if uri is None:
            from pipeline.tracking import default_store

            uri = default_store(PROJECT_ROOT)[0]
        jobs = jobs_from_mlflow(source, uri, download_to)
        where = f"{source}: MLflow experiment in {uri} has no finished job runs"
    if not jobs:
        raise InputError(where)
    return jobs


def group(jobs: list[Job]) -> list[Configuration]:
    """Jobs grouped by configuration (newest job per seed wins), in the paper's order.

    Jobs of the same choices whose other settings differ (a sweep over a setting, or runs of
    older code in one MLflow experiment) are variants, named by the settings that differ.
    """
    keys = sorted({k for j in jobs for k in j.flat if not k.startswith(IGNORED)})

    def value(job: Job, key: str) -> str:
        return json.dumps(job.flat.get(key), default=str)

    by_choices: dict[tuple, list[Job]] = {}
    for job in jobs:
        by_choices.setdefault(tuple(value(job, k) for k in CHOICES), []).append(job)
    configurations = []
    for choices_key, same in by_choices.items():
        # Only what varies within these choices (not what a choice brings along, such as
        # adjust.initial with adjust=delta_theta).
        varying = [k for k in keys if k not in CHOICES and len({value(j, k) for j in same}) > 1]
        variants: dict[tuple, dict[int, Job]] = {}
        for job in same:  # sorted paths / oldest runs first: a later one wins
            variants.setdefault(tuple(value(job, k) for k in varying), {})[job.seed] = job
        for number, (variant_key, by_seed) in enumerate(variants.items(), start=1):
            first = next(iter(by_seed.values()))
            choices = {k: first.flat.get(k) for k in CHOICES}
            differences = {k: first.flat.get(k) for k in varying}
            label = _choices_label(choices, CHOICES)
            if len(variants) > 1:  # named by their differences, or numbered if there are many
                label += (" [" + ", ".join(f"{k}={_short(v)}" for k, v in differences.items())
                          + "]" if len(varying) <= 2 else f" (variant {number})")
            configurations.append(Configuration((choices_key, variant_key), label, choices,
                                                [by_seed[s] for s in sorted(by_seed)],
                                                differences if len(variants) > 1 else {}))
    configurations.sort(key=lambda c: (str(c.choices["demo.name"]), str(c.choices["robot.name"]),
                                       str(c.choices["model.kind"]),
                                       ADJUST_ORDER.get(str(c.choices["adjust.strategy"]), 9)))
    return configurations  # (a stable sort: variants in the order they first ran)


def _choices_label(choices: dict, keys: tuple[str, ...]) -> str:
    """A configuration's name from its choices, e.g. `robot=drag demo=two_pump`."""
    return " ".join(f"{k.split('.')[0]}={choices[k]}" for k in keys)


def _short(value, width: int = 40) -> str:
    """A setting's value for a label, cut to `width` characters."""
    text = str(value)
    return text if len(text) <= width else text[: width - 1] + "…"


# ---------------------------------------------------------------------------------------------
# Numbers


def _trials_text(value: int | None) -> str:
    """A trial count, '–' for no success."""
    return "–" if value is None else str(value)


def _median_trials_text(middle: float | None) -> str:
    """A median trial to success as measured (5.5 stays 5.5), '–' for never."""
    return "–" if middle is None else f"{middle:g}"


def _range_text(values: list[float | int | None], digits: int = 0) -> str:
    """'a-b' over the known values (failures left out), '–' if none."""
    known = [v for v in values if v is not None]
    if not known:
        return "–"
    low, high = min(known), max(known)
    return f"{low:.{digits}f}" if low == high else f"{low:.{digits}f}-{high:.{digits}f}"


def _median_text(values: list[float | None], digits: int) -> str:
    """Median of the known values, '–' if none."""
    known = [v for v in values if v is not None]
    return "–" if not known else f"{statistics.median(known):.{digits}f}"


def first_stall(job: Job) -> int | None:
    """The first trial recorded as stalled (no rise, frozen model or frozen plan)."""
    return next((t["trial"] for t in job.summary["trials"] if t.get("stalled")), None)


@dataclass(frozen=True)
class Claim:
    """One of the paper's results: which jobs it is about, its number, how ours is measured."""

    what: str
    paper: str
    select: dict
    measure: Callable[[Configuration], tuple[str, str]]  # (ours, difference)
    # The choices that make a row: trial 1 (and the model fitted to it) does not depend on
    # the adjustment, so those claims pool the adjustments' jobs of a seed.
    rows_by: tuple[str, ...] = CHOICES


def _success_measure(paper_trial: int | None) -> Callable[[Configuration], tuple[str, str]]:
    """Trials to success: median (range) over seeds, against the paper's trial."""

    def measure(config: Configuration) -> tuple[str, str]:
        outcomes = config.outcomes()
        ok = sum(v is not None for v in outcomes)
        middle = config.median()
        ours = (f"median {_median_trials_text(middle)}"
                f" (range {_range_text(outcomes)}), {ok}/{len(outcomes)} succeed by trial "
                f"{config.max_trials}")
        if paper_trial is None:
            return ours, ""
        if middle is None:
            return ours, f"most seeds never succeed; the paper succeeds on trial {paper_trial}"
        delta = middle - paper_trial
        return ours, ("same trial as the paper" if delta == 0 else
                      f"{abs(delta):g} trial{'s' if abs(delta) != 1 else ''} "
                      f"{'later' if delta > 0 else 'earlier'} than the paper")

    return measure


def _imitation_measure(config: Configuration) -> tuple[str, str]:
    """Trial 1 (imitation): success count and highest point."""
    firsts = [j.trial(1) for j in config.jobs]
    firsts = [t for t in firsts if t]
    ok = sum(bool(t["success"]) for t in firsts)
    heights = [t["max_height"] for t in firsts]
    ours = (f"{ok}/{len(firsts)} succeed; highest point {_range_text(heights, 2)} "
            "(0 hanging, 1 upright)")
    return ours, "as in the paper" if ok == 0 else f"{ok} imitations succeed, the paper's fail"


def _alpha_measure(config: Configuration) -> tuple[str, str]:
    """Eq. 1 fitted to trial 1 (the model of trial 2): a1, a2 against 0.0056, 0.5506."""
    seconds = [j.trial(2) for j in config.jobs]
    a1 = [t["alpha1"] for t in seconds if t and t.get("alpha1") is not None]
    a2 = [t["alpha2"] for t in seconds if t and t.get("alpha2") is not None]
    if not a1:
        return "no trial 2", ""
    m1, m2 = statistics.median(a1), statistics.median(a2)
    ours = (f"a1 {m1:.4f} (range {_range_text(a1, 4)}), a2 {m2:.4f} "
            f"(range {_range_text(a2, 4)})")
    return ours, f"a1 {100 * (m1 / 0.0056 - 1):+.0f}%, a2 {100 * (m2 / 0.5506 - 1):+.1f}%"


def _halfway_measure(config: Configuration) -> tuple[str, str]:
    """Trial 2's highest point (the paper's nonparametric trial 2 gets half way)."""
    seconds = [j.trial(2) for j in config.jobs]
    heights = [t["max_height"] for t in seconds if t]
    up = sum(bool(t["success"]) for t in seconds if t)
    ours = (f"highest point median {_median_text(heights, 2)} (range "
            f"{_range_text(heights, 2)}), {up}/{len(heights)} succeed on trial 2")
    if not heights:
        return ours, ""
    middle = statistics.median(heights)
    return ours, f"median {abs(middle - 0.5):.2f} {'below' if middle < 0.5 else 'above'} half way"


def _stall_measure(paper_trial: int) -> Callable[[Configuration], tuple[str, str]]:
    """Pure model-based learning: successes, and the first trial recorded as a stall."""

    def measure(config: Configuration) -> tuple[str, str]:
        outcomes = config.outcomes()
        ok = sum(v is not None for v in outcomes)
        stalls = [first_stall(j) for j in config.jobs]
        ours = (f"{ok}/{len(outcomes)} succeed by trial {config.max_trials}; first stall "
                f"recorded on trial {_median_text(stalls, 0)} (range {_range_text(stalls)})")
        if ok == 0:
            middle = statistics.median([s for s in stalls if s is not None] or [math.nan])
            if math.isnan(middle):
                return ours, "never succeeds, but no stall recorded"
            return ours, (f"stalls as in the paper; {abs(middle - paper_trial):g} trials "
                          f"{'later' if middle > paper_trial else 'earlier'}"
                          if middle != paper_trial else "stalls on the same trial as the paper")
        return ours, f"{ok} seeds succeed without adjustment; the paper's run stalls"

    return measure


CLAIMS = (
    Claim("Imitation of the demonstrated hand motion fails (trial 1, Figures 5-6 dashed)",
          "fails", {"demo.name": "one_pump"}, _imitation_measure, CHOICES[:2]),
    Claim("Imitation fails, two-pump demonstration", "fails", {"demo.name": "two_pump"},
          _imitation_measure, CHOICES[:2]),
    Claim("Eq. 1 fitted to trial 1, one-pump (§6.1)", "a1 = 0.0056, a2 = 0.5506",
          {"demo.name": "one_pump", "model.kind": "parametric"}, _alpha_measure, CHOICES[:3]),
    Claim("One-pump, parametric model: swing-up succeeds (Figure 5)", "trial 2",
          {"demo.name": "one_pump", "model.kind": "parametric"}, _success_measure(2)),
    Claim("One-pump, nonparametric: trial 2 gets part of the way (Figure 6)", "half way up",
          {"demo.name": "one_pump", "model.kind": "nonparametric"}, _halfway_measure,
          CHOICES[:3]),
    Claim("One-pump, nonparametric model: swing-up succeeds (Figure 6)", "trial 3",
          {"demo.name": "one_pump", "model.kind": "nonparametric"}, _success_measure(3)),
    Claim("Two-pump, parametric, no adjustment: learning stalls (Figure 7, Table 1)",
          "no improvement after trial 3",
          {"demo.name": "two_pump", "model.kind": "parametric", "adjust.strategy": "none"},
          _stall_measure(3)),
    Claim("Two-pump, nonparametric, no adjustment: learning stalls (Figure 8)",
          "no improvement after trial 5",
          {"demo.name": "two_pump", "model.kind": "nonparametric", "adjust.strategy": "none"},
          _stall_measure(5)),
    Claim("Two-pump, parametric with Δθ search: succeeds (Figure 9, Table 1)", "trial 5",
          {"demo.name": "two_pump", "model.kind": "parametric",
           "adjust.strategy": "delta_theta"}, _success_measure(5)),
    Claim("Two-pump, nonparametric with c search: succeeds (Figure 10)", "trial 6",
          {"demo.name": "two_pump", "model.kind": "nonparametric", "adjust.strategy": "c"},
          _success_measure(6)),
    # The paper ran each search with one model only; the other pairings, against its numbers.
    Claim("Two-pump, parametric with c search: succeeds (the paper's c run, Figure 10, is "
          "nonparametric)", "trial 6",
          {"demo.name": "two_pump", "model.kind": "parametric", "adjust.strategy": "c"},
          _success_measure(6)),
    Claim("Two-pump, nonparametric with Δθ search: succeeds (the paper's Δθ run, Figure 9, is "
          "parametric)", "trial 5",
          {"demo.name": "two_pump", "model.kind": "nonparametric",
           "adjust.strategy": "delta_theta"}, _success_measure(5)),
)

# The configurations the paper's learning figures show.
FIGURES = (
    ("Figure 5", "one-pump, parametric", {"demo.name": "one_pump", "model.kind": "parametric"}),
    ("Figure 6", "one-pump, nonparametric",
     {"demo.name": "one_pump", "model.kind": "nonparametric"}),
    ("Figure 7", "two-pump, parametric, no adjustment",
     {"demo.name": "two_pump", "model.kind": "parametric", "adjust.strategy": "none"}),
    ("Figure 8", "two-pump, nonparametric, no adjustment",
     {"demo.name": "two_pump", "model.kind": "nonparametric", "adjust.strategy": "none"}),
    ("Figure 9", "two-pump, parametric, Δθ search",
     {"demo.name": "two_pump", "model.kind": "parametric", "adjust.strategy": "delta_theta"}),
    ("Figure 10", "two-pump, nonparametric, c search",
     {"demo.name": "two_pump", "model.kind": "nonparametric", "adjust.strategy": "c"}),
)


def matching(configurations: list[Configuration], select: dict) -> list[Configuration]:
    """The configurations whose settings match every key of `select`."""
    return [c for c in configurations
            if all(c.jobs[0].flat.get(k) == v for k, v in select.items())]


def pooled(configurations: list[Configuration], keys: tuple[str, ...]) -> list[Configuration]:
    """Configurations merged where they agree on `keys`, one job per seed (the first)."""
    merged: dict[tuple, Configuration] = {}
    for c in configurations:
        key = tuple(str(c.choices[k]) for k in keys)
        if key not in merged:
            merged[key] = Configuration(key, _choices_label(c.choices, keys),
                                        {k: c.choices[k] for k in keys}, [])
        seeds = {j.seed for j in merged[key].jobs}
        merged[key].jobs += [j for j in c.jobs if j.seed not in seeds]
    for c in merged.values():
        c.jobs.sort(key=lambda j: j.seed)
    return list(merged.values())


# ---------------------------------------------------------------------------------------------
# Writing


def _table(header: list[str], rows: list[list[str]]) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c).replace("|", "/") for c in row) + " |" for row in rows]
    return "\n".join(lines)


def success_table(configurations: list[Configuration]) -> str:
    """Trials to success per configuration: median, range, per seed."""
    rows = []
    for c in configurations:
        outcomes = c.outcomes()
        middle = c.median()
        rows.append([c.label, str(len(c.jobs)), f"{sum(v is not None for v in outcomes)}",
                     _median_trials_text(middle),
                     _range_text(outcomes),
                     " ".join(f"{j.seed}:{_trials_text(j.trials_to_success)}" for j in c.jobs)])
    return _table(["configuration", "seeds", "succeeded", "median", "range",
                   "trials to success per seed (–: none by trials.max)"], rows)


def variants_text(configurations: list[Configuration]) -> list[str]:
    """The settings of each numbered variant (configurations that differ in many settings)."""
    numbered = [c for c in configurations if len(c.differences) > 2]  # see `group`
    if not numbered:
        return []
    rows = [[c.label, ", ".join(f"{k}={_short(v, 60)}" for k, v in c.differences.items())]
            for c in numbered]
    return ["Variants, and the settings that set them apart:",
            _table(["configuration", "settings"], rows)]


def claims_table(configurations: list[Configuration]) -> str:
    """The paper's results beside ours, one row per matching configuration."""
    rows = []
    for claim in CLAIMS:
        found = pooled(matching(configurations, claim.select), claim.rows_by)
        if not found:
            rows.append([claim.what, claim.paper, "not run", "", ""])
        for c in found:
            ours, difference = claim.measure(c)
            rows.append([claim.what, claim.paper, c.label, ours, difference])
    return _table(["result", "paper", "our configuration", "ours", "difference"], rows)


def table_1(configurations: list[Configuration]) -> list[str]:
    """Table 1 analogues: a1, a2, Δθ per trial of each parametric two-pump Δθ configuration."""
    found = matching(configurations, {"demo.name": "two_pump", "model.kind": "parametric",
                                      "adjust.strategy": "delta_theta"})
    tables = []
    for c in found:
        job = c.representative()
        rows = []
        for t in job.summary["trials"]:
            paper = PAPER_TABLE_1.get(t["trial"], (None, None, None))
            rows.append([str(t["trial"]), _number(t.get("alpha1"), 4), _number(paper[0], 4),
                         _number(t.get("alpha2"), 4), _number(paper[1], 4),
                         _number(t.get("delta_theta"), 3), _number(paper[2], 1),
                         t["outcome"], f"{t['max_height']:.2f}",
                         t.get("stall_reasons") or ""])
        text = _table(["trial", "a1", "paper a1", "a2", "paper a2", "Δθ", "paper Δθ", "outcome",
                       "highest point", "stall recorded"], rows)
        tables.append(f"{c.label}, seed {job.seed} (the median job):\n\n{text}")
    return tables


def choice_tables(configurations: list[Configuration]) -> list[str]:
    """Per adjust=auto configuration and seed: the parameter chosen, why, and its search."""
    tables = []
    for c in matching(configurations, {"adjust.strategy": "auto"}):
        rows = []
        for job in c.jobs:
            trials = job.summary["trials"]
            chose = next((t for t in trials if t.get("chosen")), None)
            scores = ", ".join(
                f"{PARAMETER_SYMBOLS.get(name, name)} {chose[f'choice_score_{name}']:+.2f}"
                for name in PARAMETER_SYMBOLS if chose and f"choice_score_{name}" in chose)
            searched = [t for t in trials if t.get("searched")]
            values = " ".join(f"{t['trial']}:{t[t['searched']]:g}" for t in searched)
            rows.append([str(job.seed), str(chose["trial"]) if chose else "–",
                         PARAMETER_SYMBOLS.get(chose["chosen"], chose["chosen"]) if chose else "–",
                         scores, values, _trials_text(job.trials_to_success)])
        tables.append(f"{c.label}:\n\n" + _table(
            ["seed", "chosen after trial", "parameter", "scores", "values tried (trial:value)",
             "trials to success"], rows))
    return tables


def _number(value, digits: int) -> str:
    """A number with fixed digits, '-' for none."""
    return "-" if value is None else f"{value:.{digits}f}"


def success_figure(configurations: list[Configuration], path: Path) -> None:
    """Trials to success per configuration, one dot per seed (failures to the right)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    height = 1.2 + 0.42 * len(configurations)
    label_inches = 0.065 * max(len(c.label) for c in configurations)  # at 8 pt
    fig = Figure(figsize=(5.0 + label_inches, height), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    top = max(c.max_trials for c in configurations)
    for row, c in enumerate(configurations):
        outcomes = c.outcomes()
        values = sorted(top + 1 if v is None else v for v in outcomes)
        offsets = {}
        for v in values:
            offsets[v] = offsets.get(v, 0) + 1
            ax.plot(v, row + 0.06 * (offsets[v] - 1) - 0.27, "o", ms=4,
                    color="tab:red" if v > top else "tab:blue")
        middle = c.median()
        if middle is not None:
            ax.plot([middle, middle], [row - 0.3, row + 0.5], color="black", linewidth=1.5)
    ax.set_yticks(range(len(configurations)), [c.label for c in configurations], fontsize=8)
    ax.set_xticks(range(1, top + 2), [*map(str, range(1, top + 1)), "none"])
    ax.set_xlabel("trial of first success (dots: seeds; bar: median; red: no success)")
    ax.invert_yaxis()
    ax.grid(axis="x", color="0.9")
    io.atomic_write(path, lambda handle: fig.savefig(handle, format="png", dpi=110))


def write_report(jobs: list[Job], out: Path, source: str, stamped: bool = True) -> Path:
    """Write report.md and its images into `out` (replacing it whole); return report.md.

    `stamped` adds the date and the commit; a DVC output leaves them out, since they would
    change its hash on every run.
    """
    configurations = group(jobs)
    with io.replaced_folder(out) as staging:
        _write_contents(configurations, staging, source, len(jobs), stamped)
    return Path(out) / "report.md"


def _write_contents(configurations: list[Configuration], folder: Path, source: str,
                    n_jobs: int, stamped: bool) -> None:
    """The report's Markdown and images in `folder`."""
    success_figure(configurations, folder / "trials_to_success.png")
    stamp = (f" Written {date.today().isoformat()} at commit {project_commit() or 'unknown'}."
             if stamped else "")
    parts = [
        "# Robot learning from demonstration: our runs beside Atkeson & Schaal (1997)",
        f"Source: `{source}`, {n_jobs} jobs in {len(configurations)} configurations.{stamp}",
        "## Trials to success",
        "The trial on which the pendulum was first swung up and balanced, over the seeds run. "
        "The median counts a seed that never succeeded as later than any trial.",
        success_table(configurations),
        *variants_text(configurations),
        "![Trials to success per configuration](trials_to_success.png)",
        "## The paper's results beside ours",
        claims_table(configurations),
    ]
    tables = table_1(configurations)
    if tables:
        parts.append("## Table 1: model parameters and shifts of the final position")
        parts.append("The paper's Table 1 is one run (parametric, two-pump, Δθ search from "
                     "trial 4, success on trial 5); ours is the job of the median seed.")
        parts += tables
    choices = choice_tables(configurations)
    if choices:
        parts.append("## adjust=auto: the task parameter chosen")
        parts.append("Once learning stalls, the failed trial is planned again with each task "
                     "parameter moved as its search would move it; the score is the cosine "
                     "between the move's predicted effect on the executed trajectory (the "
                     "change of the plan, plus the change of the arm's following error with "
                     "the plan's hand demand) and the correction the execution asks for "
                     "(Eq. 6 metric; 1: a multiple of the move cancels the deviation). Δθ: "
                     "angle at the transition (rad), Δω: its angular velocity (rad/s), c: the "
                     "pace of the demonstration.")
        parts += choices
    figures = []
    for name, what, select in FIGURES:
        # One per robot: the first configuration in the paper's order (no adjustment first).
        shown = {}
        for c in matching(configurations, select):
            shown.setdefault(c.choices["robot.name"], c)
        for c in shown.values():
            job = c.representative()
            if job.figure is None:
                continue
            file = f"{name.lower().replace(' ', '')}_{len(figures)}.png"
            shutil.copyfile(job.figure, folder / file)
            figures.append(f"### {name} ({what}): {c.label}, seed {job.seed}, "
                           f"trials to success {_trials_text(job.trials_to_success)}\n\n"
                           f"![{name}]({file})")
    if figures:
        parts.append("## Learning figures (style of the paper's Figures 5-10)")
        parts.append("Hand position (top) and pendulum angle (bottom) against time: the "
                     "demonstration dotted, the imitation (trial 1) dashed, each later trial "
                     "solid. One job per configuration: the seed of median trials to success.")
        parts += figures
    io.write_text(folder / "report.md", "\n\n".join(parts) + "\n")


@exit_on_input_error
def main(argv: list[str] | None = None) -> None:
    """Build the report of SOURCE into --out and print where it is."""
    parser = argparse.ArgumentParser(
        prog="python -m pipeline.report",
        description="Markdown report of finished jobs beside the paper's numbers.")
    parser.add_argument("source", help="a folder of job directories, or an MLflow experiment")
    parser.add_argument("--out", required=True, type=Path, help="the report's folder")
    parser.add_argument("--tracking-uri", default=None,
                        help="MLflow tracking URI (default: the project's SQLite store)")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as downloads:
        jobs = load_jobs(args.source, args.tracking_uri, Path(downloads))
        path = write_report(jobs, args.out, args.source)
    print(f"report of {len(jobs)} jobs -> {path}")


if __name__ == "__main__":
    main()
