# @package _global_
# Every registered descriptor on TOSCA and SHREC'07 into one report (python run.py experiment=descriptors).
defaults:
  - override /task: descriptors
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_descriptors
