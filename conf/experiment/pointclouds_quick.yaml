# @package _global_
# The point-cloud report's machinery on the synthetic dataset only (a smoke test, for CI).
defaults:
  - /dataset@task.datasets.synthetic: synthetic
  - override /task: pointclouds
  - override /dataset@task.datasets.tosca: null
  - override /dataset@task.datasets.shrec07: null
task:
  command: python run.py experiment=pointclouds_quick
  n_points: [500, 1000]
  knn_sweep: {dataset: synthetic, n_points: 1000, n_neighbors: [6, 10], t_rules: [dmax, median]}
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_pointclouds_quick
