"""`python -m pipeline.robustness [OVERRIDE ...]`: the learner over many plants.

`mode=draws` (the default) runs the robustness study over plants drawn from ranges
(`pipeline.draws`), `mode=sensitivity` the sensitivity benchmark, one plant parameter at a time
(`pipeline.sensitivity`). OVERRIDEs are Hydra overrides of conf/robustness.yaml, e.g.
`plants=10 n_jobs=2`; every learner configuration is checked before anything runs, and a bad
value stops with one line, exit 2.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from pipeline.config import StudyMode, compose_robustness
from pipeline.draws import run_study, summaries, write_outputs
from pipeline.errors import exit_on_input_error, exit_on_interrupt, interruptible
from pipeline.project import PROJECT_ROOT
from pipeline.sensitivity import run_benchmark
from pipeline.study import learner_configs


@exit_on_input_error
@exit_on_interrupt
def main(argv: list[str] | None = None) -> None:
    """Run the study of conf/robustness.yaml with the overrides, write its files, print them."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.robustness",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("overrides", nargs="*",
                        help="Hydra overrides of conf/robustness.yaml, e.g. plants=10 n_jobs=2")
    parser.add_argument("--out", type=Path, help="the output folder (default "
                        "outputs/robustness, with mode=sensitivity outputs/sensitivity)")
    args = parser.parse_args(argv)
    study = compose_robustness(args.overrides)
    configs = learner_configs(study)  # every learner configuration checked before anything runs
    # SIGINT/SIGTERM stop either mode with one line, their staged outputs removed.
    with interruptible():
        if study.mode == StudyMode.sensitivity:
            run_benchmark(study, configs, args.out or PROJECT_ROOT / "outputs" / "sensitivity")
            return
        args.out = args.out or PROJECT_ROOT / "outputs" / "robustness"
        results = run_study(study, configs)
        write_outputs(results, args.out)
    for name, s in summaries(results).items():
        print(f"{name}: {s['succeeded']}/{s['plants']} succeeded "
              f"({100 * s['success_rate']:.0f}%)")
    print(f"{results['wall_time_s']:.0f} s -> {args.out / 'robustness.md'}")


if __name__ == "__main__":
    main()
