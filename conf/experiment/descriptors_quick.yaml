# @package _global_
# The descriptor report's machinery on the synthetic dataset only (a smoke test, for CI).
defaults:
  - /dataset@task.datasets.synthetic: synthetic
  - override /task: descriptors
  - override /dataset@task.datasets.tosca: null
  - override /dataset@task.datasets.shrec07: null
task:
  command: python run.py experiment=descriptors_quick
  n_splits: 4
  n_repeats: 2
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_descriptors_quick
