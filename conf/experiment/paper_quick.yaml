# @package _global_
# The paper report's machinery on the synthetic dataset only, in about a minute (a smoke test).
defaults:
  - override /task: paper
task:
  datasets: [synthetic]
  svm_dataset: synthetic
  n_splits: 4
  n_repeats: 2
  figure2: {dataset: synthetic, label: capsule, factor: 0.7}
  robustness:
    dataset: synthetic
