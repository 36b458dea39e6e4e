# @package _global_
# ShapeGoogle's bags against the quantiles of their own signature under the SHREC'10 transformations
# (python run.py experiment=robustness_bags [dataset=NAME]): HKS, WKS, and BoF and SS-BoF of each, on TOSCA.
# The bags' vocabulary is learnt from the clean shapes (task.vocabulary.source=clean; or another dataset's name),
# never from a transformed one. Every transformed shape is solved with its eigenvectors: this costs about four
# times the paper's five descriptors (task.strengths=[1,3,5] or dataset.params.classes=[...] for less).
defaults:
  - override /task: robustness_benchmark
  - override /dataset: tosca
task:
  command: python run.py experiment=robustness_bags
  descriptors: [hks, wks, bof, ssbof]
  variants:
    "BoF (WKS)": {name: bof, params: {signature: wks, n_eigs: 100}}
    "SS-BoF (WKS)": {name: ssbof, params: {signature: wks, n_eigs: 100}}
  vocabulary: {source: clean}
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_robustness_bags_${dataset.name}
