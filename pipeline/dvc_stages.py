"""DVC stage entry points: `python -m pipeline.dvc_stages STAGE [TRIAL]`.

Each stage of `dvc.yaml` is one process reading the composed config from `params.yaml` (which
`dvc exp run -S ...` rewrites through DVC's Hydra composition) and working in `outputs/`. The
steps and their order are `pipeline.steps.sequence`'s: `demonstrate`, `ingest`, then a stage
per trial, `trial K`, running that trial's fit, plan, execute and evaluate in one process (DVC
reads and rewrites dvc.lock around every stage, so a stage per step and trial cost more than
the steps). A stage imports its own steps' modules only, which is what its `deps` in dvc.yaml
list (`pipeline.dvcfile`); the `report` stage is `python -m pipeline.dvc_report`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from pipeline import io
from pipeline.config import Config, compose, load_params
from pipeline.errors import exit_on_input_error, exit_on_interrupt, interruptible
from pipeline.steps.sequence import DEMONSTRATE, INGEST, TRIAL_STEPS, run_trial
from stages.errors import InputError

UNROLLED_TRIALS = 8  # trial stages in dvc.yaml; trials.max may not exceed it
TRIAL = "trial"  # the stage of one trial's steps
STAGES = {DEMONSTRATE.name: (DEMONSTRATE,), INGEST.name: (INGEST,), TRIAL: TRIAL_STEPS}
OUTPUTS = Path("outputs")
PARAMS = Path("params.yaml")


def stage_config() -> Config:
    """The composed config of this experiment (params.yaml in DVC's working directory)."""
    config = load_params(PARAMS)
    if config.trials.max > UNROLLED_TRIALS:
        raise InputError(
            f"config trials.max = {config.trials.max}: dvc.yaml unrolls {UNROLLED_TRIALS} "
            "trials; use `python -m pipeline.run` for more"
        )
    return config


@exit_on_input_error
@exit_on_interrupt
@interruptible()
def main(argv: list[str] | None = None) -> None:
    """Run one DVC stage; SIGINT/SIGTERM stop it with one line, its MLflow runs KILLED."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.dvc_stages")
    parser.add_argument("stage", choices=("params", *STAGES))
    parser.add_argument("trial", nargs="?", type=int)
    args = parser.parse_args(argv)
    if args.stage == "params":
        return write_params(PARAMS)
    if args.stage != TRIAL:
        STAGES[args.stage][0].run(stage_config(), OUTPUTS)
        return None
    if args.trial is None or not 1 <= args.trial <= UNROLLED_TRIALS:
        parser.error(f"{args.stage} needs a trial number 1..{UNROLLED_TRIALS}")
    run_trial(stage_config(), OUTPUTS, args.trial)
    return None


def composed_params(overrides: list[str] | None = None) -> dict:
    """`conf/` composed, as plain data; with no overrides, what params.yaml holds."""
    return compose(overrides).as_dict()


def write_params(path: Path, overrides: list[str] | None = None) -> None:
    """Regenerate params.yaml from conf/ (DVC's `exp run -S` does the same through Hydra)."""
    header = "# Generated from conf/ by `python -m pipeline.dvc_stages params`; do not edit.\n"
    io.write_text(path, header + yaml.safe_dump(composed_params(overrides), sort_keys=False))


if __name__ == "__main__":
    main()
