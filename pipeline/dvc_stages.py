"""DVC stage entry points: `python -m pipeline.dvc_stages STEP [TRIAL]`.

Each stage of dvc.yaml runs one step of `pipeline.steps.sequence` in its own process, in
`outputs/`, with the composed config of `params.yaml` (which `dvc exp run -S ...` rewrites
through DVC's Hydra composition): `demonstrate`, `ingest`, or trial K's `fit`, `plan`,
`execute` or `evaluate`. A trial's stage first reads whether its trial runs (the previous
trial's learner state, `trials.max`); one after the success writes its skip markers and ends,
having loaded the standard library and PyYAML only. One that runs imports its own step's
module and nothing of the other steps: that module's imports are its deps in dvc.yaml
(`pipeline.dvcfile`). The `report` stage is `python -m pipeline.dvc_report`.
"""

from __future__ import annotations

import argparse
import importlib
from pathlib import Path

import yaml

from pipeline.errors import exit_on_input_error, exit_on_interrupt, interruptible
from pipeline.steps.sequence import STEPS, Step
from pipeline.steps.skip import stand_in, trial_runs
from stages.errors import InputError

UNROLLED_TRIALS = 8  # trials in dvc.yaml; trials.max may not exceed it
OUTPUTS = Path("outputs")
PARAMS = Path("params.yaml")


def stage_config():
    """The composed config of this experiment (params.yaml in DVC's working directory)."""
    # Imported once a stage runs: one skipping its trial takes 0.1 s, not a step's 1.5-3 s.
    from pipeline.config import load_params

    config = load_params(PARAMS)
    if config.trials.max > UNROLLED_TRIALS:
        raise InputError(
            f"config trials.max = {config.trials.max}: dvc.yaml unrolls {UNROLLED_TRIALS} "
            "trials; use `python -m pipeline.run` for more"
        )
    return config


def known_trials_max() -> int | None:
    """params.yaml's `trials.max` where it is a count within the unrolled trials; None leaves
    the decision to the stage that runs, which validates the whole config."""
    try:
        value = yaml.safe_load(PARAMS.read_text())["trials"]["max"]
    except (OSError, yaml.YAMLError, KeyError, TypeError):
        return None
    valid = isinstance(value, int) and not isinstance(value, bool)
    return value if valid and 1 <= value <= UNROLLED_TRIALS else None


def skipped(k: int) -> bool:
    """Whether trial k is known not to run (an earlier trial succeeded, or k is beyond
    trials.max); anything unreadable is left to the stage that runs."""
    trials_max = known_trials_max()
    try:
        return trials_max is not None and not trial_runs(OUTPUTS, k, trials_max)
    except (OSError, ValueError, KeyError, TypeError):
        return False


def run(step: Step, trial: list[int]) -> None:
    """Run a step on outputs/ with the stage's config."""
    config = stage_config()
    # The step's own module only, and once it runs (as `stage_config`'s import): its stage's
    # deps are that module's imports.
    work = getattr(importlib.import_module(step.module), step.name)
    work(config, OUTPUTS, *trial)


@exit_on_input_error
@exit_on_interrupt
@interruptible()
def main(argv: list[str] | None = None) -> None:
    """Run one DVC stage; SIGINT/SIGTERM stop it with one line."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.dvc_stages")
    parser.add_argument("step", choices=STEPS)
    parser.add_argument("trial", nargs="?", type=int)
    args = parser.parse_args(argv)
    step = STEPS[args.step]
    if not step.trial:
        if args.trial is not None:
            parser.error(f"{step.name} takes no trial number")
        return run(step, [])
    if args.trial is None or not 1 <= args.trial <= UNROLLED_TRIALS:
        parser.error(f"{step.name} needs a trial number 1..{UNROLLED_TRIALS}")
    if skipped(args.trial):
        return stand_in(OUTPUTS, step, args.trial)
    return run(step, [args.trial])


if __name__ == "__main__":
    main()
