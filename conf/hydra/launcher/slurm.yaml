# Slurm through hydra-submitit-launcher (`pip install -e '.[slurm]'`): one array task per job
# (docs/scale-out.md).
#   python -m pipeline.run -m hydra/launcher=slurm hydra.launcher.partition=cpu seed=0,1,2
# Needs a shared file system for the sweep folder and an MLflow server (`tracking.uri=http://...`):
# SQLite on a network file system is not safe for many writers.
defaults:
  - submitit_slurm
  - _self_

partition: null  # the cluster's default partition unless given
cpus_per_task: 1  # a job is single-threaded: MuJoCo steps, small least squares
mem_gb: 2  # several times one default job's peak with tracking (docs/speed.md)
timeout_min: 30  # far above one default job's run time (docs/speed.md): room for slow nodes
array_parallelism: 64  # jobs of one sweep running at once
