# @package _global_
# The paper report's machinery on the synthetic dataset only (about 40 s on 2 cores; a smoke test).
defaults:
  - /dataset@task.datasets.synthetic: synthetic
  - override /task: paper
  - override /dataset@task.datasets.tosca: null
  - override /dataset@task.datasets.shrec07: null
  - override /dataset@task.datasets.shrec07_mcgill: null
task:
  svm_dataset: synthetic
  n_splits: 4
  n_repeats: 2
  figure2: {dataset: synthetic, label: capsule, factor: 0.7}
  robustness:
    dataset: synthetic
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_paper_quick
