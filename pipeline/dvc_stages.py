"""DVC stage entry points: `python -m pipeline.dvc_stages STAGE [TRIAL]`.

Each stage of `dvc.yaml` is one process reading the composed config from `params.yaml` (which
`dvc exp run -S ...` rewrites through DVC's Hydra composition) and working in `outputs/`.
Imports stay lazy so that a stage starts quickly.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from pipeline.errors import exit_on_input_error, exit_on_interrupt, interruptible
from stages.vocabulary import InputError

UNROLLED_TRIALS = 8  # trial stages in dvc.yaml; trials.max may not exceed it
OUTPUTS = Path("outputs")
TRIAL_STAGES = ("fit", "plan", "execute", "evaluate")


def _config():
    """The composed config of this experiment (params.yaml in DVC's working directory)."""
    from pipeline.config import load_params

    config = load_params(Path("params.yaml"))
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
    parser.add_argument("stage", choices=("params", "demonstrate", "ingest", *TRIAL_STAGES,
                                          "report"))
    parser.add_argument("trial", nargs="?", type=int)
    args = parser.parse_args(argv)
    if args.stage == "params":
        return write_params(Path("params.yaml"))
    from pipeline import steps

    config = _config()
    if args.stage == "demonstrate":
        steps.demonstrate(config, OUTPUTS)
    elif args.stage == "ingest":
        steps.ingest(config, OUTPUTS, OUTPUTS / "demo" / "demonstration.csv",
                     OUTPUTS / "demo" / "balancing.csv")
    elif args.stage in TRIAL_STAGES:
        if args.trial is None or not 1 <= args.trial <= UNROLLED_TRIALS:
            parser.error(f"{args.stage} needs a trial number 1..{UNROLLED_TRIALS}")
        getattr(steps, args.stage)(config, OUTPUTS, args.trial)
    else:
        from pipeline.job import report
        from pipeline.report import job_at, write_report

        steps.summarize(config, OUTPUTS, UNROLLED_TRIALS)
        report(config, OUTPUTS, UNROLLED_TRIALS)
        write_report([job_at(OUTPUTS)], OUTPUTS / "report", "dvc repro (params.yaml)",
                     stamped=False)


def composed_params(overrides: list[str] | None = None) -> dict:
    """`conf/` composed, as plain data; with no overrides, what params.yaml holds."""
    from pipeline.config import compose

    return compose(overrides).as_dict()


def write_params(path: Path, overrides: list[str] | None = None) -> None:
    """Regenerate params.yaml from conf/ (DVC's `exp run -S` does the same through Hydra)."""
    import yaml

    from pipeline.io import write_text

    header = "# Generated from conf/ by `python -m pipeline.dvc_stages params`; do not edit.\n"
    write_text(path, header + yaml.safe_dump(composed_params(overrides), sort_keys=False))


if __name__ == "__main__":
    main()
