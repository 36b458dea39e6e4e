# @package _global_
# The tuning report's machinery on two synthetic sets of different seeds (a smoke test, for CI).
defaults:
  - /dataset@task.datasets.synthetic_b: synthetic
  - override /task: tune
  - override /dataset@task.datasets.tosca: null
  - override /dataset@task.datasets.shrec07: null
task:
  command: python run.py experiment=tuning_quick
  datasets:
    synthetic_b: {params: {seed: 1, per_class: 6}}
  transfer: [[synthetic, synthetic_b], [synthetic_b, synthetic]]
  default_from: [synthetic, synthetic_b]
  n_splits: 3
  n_repeats: 1
  inner_splits: 2
  vocabulary: {per_dataset: {synthetic: synthetic_b, synthetic_b: synthetic}}
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_tuning_quick
