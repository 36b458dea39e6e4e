# One process, no parallelism (debugging, profiling).
defaults:
  - default
  - _self_
n_jobs: 1
backend: serial
