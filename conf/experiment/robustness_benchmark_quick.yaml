# @package _global_
# The robustness benchmark's machinery on 4 synthetic shapes per class at strengths 1 and 5 (a smoke test, for CI);
# the tubes coiled (dataset.params.coil: 1.5 turns), so that topology has parts to weld on every shape.
defaults:
  - override /task: robustness_benchmark
  - override /dataset: synthetic
dataset:
  params: {per_class: 4, coil: 1.5}
task:
  command: python run.py experiment=robustness_benchmark_quick
  strengths: [1, 5]
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_robustness_benchmark_quick
