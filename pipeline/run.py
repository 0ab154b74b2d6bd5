"""`python -m pipeline.run`: the Hydra app; one job per config, multirun for sweeps.

    python -m pipeline.run                          # parametric, one-pump, delta_theta
    python -m pipeline.run -m adjust=none,delta_theta seed=0,1,2
    python -m pipeline.run -m hydra/launcher=joblib seed=0,1   # parallel jobs
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from pipeline.config import compose, group_options, no_option, parse_overrides, validate
from pipeline.errors import Interrupted, exit_on_input_error, exit_on_interrupt
from pipeline.job import run_job
from pipeline.steps.demonstrate import check_user_files
from stages.errors import InputError


def _discard_if_empty(job_dir: Path) -> None:
    """Remove a job folder holding only Hydra's own bookkeeping (a job refused before it ran).

    Hydra also created the folders between the working directory's top output folder and the
    job (`outputs/runs/`): those go too while they are empty, the top folder itself stays.
    """
    if not (job_dir.is_dir()
            and all(p.name in (".hydra", "run.log") for p in job_dir.iterdir())):
        return
    shutil.rmtree(job_dir, ignore_errors=True)
    try:
        relative = job_dir.resolve().relative_to(Path.cwd().resolve())
    except ValueError:
        return
    for parent in list(relative.parents)[:-2]:  # below the top folder (and ".")
        try:
            parent.rmdir()
        except OSError:
            break


@hydra.main(config_path="../conf", config_name="config", version_base="1.3")
@exit_on_input_error
@exit_on_interrupt
def main(cfg: DictConfig) -> float:
    """Validate the composed config, run the job into Hydra's job directory, print the result.

    A job refused (bad input, unreachable server), interrupted or skipped as already finished
    leaves no job folder.
    """
    hydra = HydraConfig.get()
    job_dir = Path(hydra.runtime.output_dir)
    try:
        config = validate(cfg)
        # A single job overlaps MLflow's import with its trials; a sweep's worker process
        # imports it once for all its jobs.
        summary = run_job(config, job_dir, overlap_tracking=hydra.mode != RunMode.MULTIRUN)
    except InputError:
        _discard_if_empty(job_dir)
        raise
    except Interrupted as stop:
        _discard_if_empty(job_dir)
        stop.context = f"job stopped, its unfinished outputs removed ({job_dir})"
        raise
    if summary is None:
        _discard_if_empty(job_dir)
        return 0.0
    trials = summary["trials_to_success"]
    # A sweep's job is numbered as Hydra's launch lines number it ("#3 : seed=1"), and its line
    # is flushed at once: a sweep's workers write to a pipe, which would hold it to the end.
    number = f"#{hydra.job.num} " if hydra.mode == RunMode.MULTIRUN else ""
    print(f"{number}{config.job_name()}: "
          f"{'success on trial ' + str(trials) if trials else 'no success'}"
          f" ({len(summary['trials'])} trials) -> {job_dir / 'summary.json'}", flush=True)
    return float(trials or 0)


@exit_on_input_error
def preflight(argv: list[str]) -> None:
    """Check the config overrides (with each value of a sweep) before Hydra starts any job.

    Hydra itself reports an unknown group option or key on several lines with exit status 1,
    after creating job folders; here it is one line naming the override, status 2, nothing
    written. A demonstration file an override names is checked for its format too (the checks
    that need the rest of the config run in the job). Of Hydra's own settings only the choice
    of an option of a Hydra group is checked (`hydra/launcher=NAME` against the launchers that
    exist); the rest (hydra.*) is left to Hydra.
    """
    assignments = [a for a in argv if "=" in a and not a.startswith("-")]
    own = [a for a in assignments if a.lstrip("+~").startswith("hydra")]
    check_hydra_choices([a for a in own if a.lstrip("+~").startswith("hydra/")])
    given = [a for a in assignments if a not in own]
    overrides = parse_overrides(given)
    # The fixed overrides together (a robot model's file and its joint names go together)
    # with the first value of every sweep (a swept model file is what its fixed joint names
    # need), then each value of each sweep with the others' first.
    fixed = [o.input_line for o in overrides if not o.is_sweep_override()]
    swept = {o.get_key_element(): o for o in overrides if o.is_sweep_override()}
    first = {key: next(iter(o.sweep_string_iterator()), None) for key, o in swept.items()}
    first = {key: value for key, value in first.items() if value is not None}

    def chosen(**values: str) -> list[str]:
        """The fixed overrides and one value per sweep: `values` where given, else the first."""
        return fixed + [f"{key}={value}" for key, value in {**first, **values}.items()]

    checks = [(chosen(), "overrides " + " ".join(chosen()))]
    for key, override in swept.items():
        checks += [(chosen(**{key: value}), f"override {override.input_line!r}")
                   for value in override.sweep_string_iterator()]
    for composed, origin in checks:
        try:
            check_user_files(compose(composed))
        except InputError as error:
            raise InputError(f"{error} (from {origin})") from None


def check_hydra_choices(given: list[str]) -> None:
    """Each option chosen for a Hydra group (`hydra/launcher=slurm`, swept values too) exists.

    Hydra reports a missing one on a dozen lines with exit status 1; a group that does not
    exist at all is left to Hydra.
    """
    for override in parse_overrides(given):
        if override.is_delete():
            continue
        group = override.get_key_element().lstrip("+~").split("@", 1)[0]
        options = group_options(group)
        values = (list(override.sweep_string_iterator()) if override.is_sweep_override()
                  else [override.get_value_element_as_str()])
        missing = [v for v in values if v not in options]
        if options and missing:
            raise InputError(no_option(override.input_line, group, missing[0], options))


if __name__ == "__main__":
    preflight(sys.argv[1:])
    main()
