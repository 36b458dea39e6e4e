# Per-shape work on a Dask cluster: an existing scheduler (address) or a LocalCluster of n_jobs
# single-threaded workers. For Slurm/PBS start the cluster with dask-jobqueue and pass its address.
n_jobs: 2
backend: dask
address: null              # e.g. tcp://scheduler:8786
cache: true                # the cache directory (paths.cache) must be visible to every worker
check: false
progress: null
prefetch: [lesi, shapedna, shapedna_normalized, cshapedna, gps]
