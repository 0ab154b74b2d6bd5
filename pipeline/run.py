"""`python -m pipeline.run`: the Hydra app; one job per config, multirun for sweeps.

    python -m pipeline.run                          # parametric, one-pump, delta_theta
    python -m pipeline.run -m adjust=none,delta_theta seed=0,1,2
    python -m pipeline.run -m hydra/launcher=joblib seed=0,1   # parallel jobs
"""

from __future__ import annotations

from pathlib import Path

import hydra
from omegaconf import DictConfig

from pipeline.config import validate
from pipeline.errors import exit_on_input_error
from pipeline.job import run_job


def _discard_if_empty(job_dir: Path) -> None:
    """Remove a job folder holding only Hydra's own bookkeeping (a job refused before it ran)."""
    import shutil

    if job_dir.is_dir() and all(p.name in (".hydra", "run.log") for p in job_dir.iterdir()):
        shutil.rmtree(job_dir, ignore_errors=True)


@hydra.main(config_path="../conf", config_name="config", version_base="1.3")
@exit_on_input_error
def main(cfg: DictConfig) -> float:
    """Validate the composed config, run the job into Hydra's job directory, print the result."""
    from hydra.core.hydra_config import HydraConfig

    from pipeline.vocabulary import InputError

    job_dir = Path(HydraConfig.get().runtime.output_dir)
    try:
        config = validate(cfg)
        summary = run_job(config, job_dir)
    except InputError:
        _discard_if_empty(job_dir)
        raise
    trials = summary["trials_to_success"]
    print(f"{config.job_name()}: {'success on trial ' + str(trials) if trials else 'no success'}"
          f" ({len(summary['trials'])} trials) -> {job_dir / 'summary.json'}")
    return float(trials or 0)


if __name__ == "__main__":
    main()
