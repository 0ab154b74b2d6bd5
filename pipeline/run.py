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


@hydra.main(config_path="../conf", config_name="config", version_base="1.3")
@exit_on_input_error
def main(cfg: DictConfig) -> float:
    """Validate the composed config, run the job into Hydra's job directory, print the result."""
    from hydra.core.hydra_config import HydraConfig

    config = validate(cfg)
    job_dir = Path(HydraConfig.get().runtime.output_dir)
    summary = run_job(config, job_dir)
    trials = summary["trials_to_success"]
    print(f"{config.job_name()}: {'success on trial ' + str(trials) if trials else 'no success'}"
          f" ({len(summary['trials'])} trials) -> {job_dir / 'summary.json'}")
    return float(trials or 0)


if __name__ == "__main__":
    main()
