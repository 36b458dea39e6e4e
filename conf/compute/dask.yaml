# Per-shape work on a Dask cluster: an existing scheduler (address) or a LocalCluster of n_jobs
# single-threaded workers. For Slurm/PBS start the cluster with dask-jobqueue and pass its address.
# The cache directory (paths.cache) must be visible to every worker.
defaults:
  - default
  - _self_
backend: dask
address: null              # e.g. tcp://scheduler:8786
