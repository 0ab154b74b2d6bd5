# A running Ray cluster through hydra-ray-launcher (`pip install -e '.[ray]'`): one task per job
# (docs/tracking.md).
#   RAY_ADDRESS=head-node:6379 python -m pipeline.run -m hydra/launcher=ray_cluster seed=0,1,2
# `hydra/launcher=ray` instead starts a local Ray instance on this machine.
defaults:
  - ray
  - _self_

ray:
  init:
    address: auto  # RAY_ADDRESS if set, else the cluster last started here with `ray start`
    # The plugin sets a 75 MB object store for the instance it starts; Ray refuses that
    # setting when connecting to an existing cluster.
    object_store_memory: null
  remote:
    num_cpus: 1  # a job is single-threaded
