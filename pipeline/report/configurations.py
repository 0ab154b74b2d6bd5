"""Jobs grouped into configurations: all settings but the seed, one job per seed.

A configuration is a job's config without its seed and tracking settings; configurations are
named by their robot, demo, model and adjustment, plus any other setting that varies among the
jobs.
"""

from __future__ import annotations

import json
import math
import statistics
from dataclasses import dataclass, field

from pipeline.report.jobs import Job
from pipeline.report.markdown import short_text

CHOICES = ("robot.name", "demo.name", "model.kind", "adjust.strategy")
IGNORED = ("seed", "tracking.")  # not part of a configuration
ADJUST_ORDER = {"none": 0, "delta_theta": 1, "c": 2, "terminal_velocity": 3, "auto": 4}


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
            """How far the job's trials to success is from the median (never: infinitely)."""
            value = math.inf if job.trials_to_success is None else job.trials_to_success
            if middle is None:
                return 0.0 if math.isinf(value) else 1.0
            return abs(value - middle)

        return min(self.jobs, key=lambda job: (distance(job), job.seed))


def group(jobs: list[Job]) -> list[Configuration]:
    """Jobs grouped by configuration (newest job per seed wins), in the paper's order.

    Jobs of the same choices whose other settings differ (a sweep over a setting, or runs of
    older code in one MLflow experiment) are variants, named by the settings that differ.
    """
    keys = sorted({k for j in jobs for k in j.flat if not k.startswith(IGNORED)})

    def value(job: Job, key: str) -> str:
        """The job's setting `key` as comparable text."""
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
            label = choices_label(choices, CHOICES)
            if len(variants) > 1:  # named by their differences, or numbered if there are many
                label += (" [" + ", ".join(f"{k}={short_text(v)}" for k, v in differences.items())
                          + "]" if len(varying) <= 2 else f" (variant {number})")
            configurations.append(Configuration((choices_key, variant_key), label, choices,
                                                [by_seed[s] for s in sorted(by_seed)],
                                                differences if len(variants) > 1 else {}))
    configurations.sort(key=lambda c: (str(c.choices["demo.name"]), str(c.choices["robot.name"]),
                                       str(c.choices["model.kind"]),
                                       ADJUST_ORDER.get(str(c.choices["adjust.strategy"]), 9)))
    return configurations  # (a stable sort: variants in the order they first ran)


def choices_label(choices: dict, keys: tuple[str, ...]) -> str:
    """A configuration's name from its choices, e.g. `robot=drag demo=two_pump`."""
    return " ".join(f"{k.split('.')[0]}={choices[k]}" for k in keys)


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
            merged[key] = Configuration(key, choices_label(c.choices, keys),
                                        {k: c.choices[k] for k in keys}, [])
        seeds = {j.seed for j in merged[key].jobs}
        merged[key].jobs += [j for j in c.jobs if j.seed not in seeds]
    for c in merged.values():
        c.jobs.sort(key=lambda j: j.seed)
    return list(merged.values())
