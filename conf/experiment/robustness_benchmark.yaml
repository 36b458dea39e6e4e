# @package _global_
# The SHREC'10 robustness benchmark on TOSCA (python run.py experiment=robustness_benchmark; dataset=NAME for another).
defaults:
  - override /task: robustness_benchmark
  - override /dataset: tosca
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_robustness_benchmark_${dataset.name}
