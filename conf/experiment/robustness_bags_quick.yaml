# @package _global_
# The bags' robustness report on 4 synthetic shapes per class at strengths 1 and 5 (a smoke test, for CI).
defaults:
  - override /task: robustness_benchmark
  - override /dataset: synthetic
dataset:
  params: {per_class: 4, coil: 1.5}
task:
  command: python run.py experiment=robustness_bags_quick
  descriptors: [hks, wks, bof, ssbof]
  variants:
    "BoF (WKS)": {name: bof, params: {signature: wks, n_eigs: 100}}
  vocabulary: {source: clean}
  strengths: [1, 5]
  picture_strengths: []
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_robustness_bags_quick
