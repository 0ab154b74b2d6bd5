# joblib with one worker per core: the launcher of the sweeps in conf/sweep/ on one machine.
# Its settings live here, not in the sweep files, so that a launcher chosen on the command line
# (`+sweep=paper hydra/launcher=slurm`) replaces it whole (docs/scale-out.md).
defaults:
  - joblib
  - _self_

n_jobs: -1  # one worker per core
