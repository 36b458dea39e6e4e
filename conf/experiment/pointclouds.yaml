# @package _global_
# Point clouds against meshes on TOSCA and SHREC'07 into one report (python run.py experiment=pointclouds).
defaults:
  - override /task: pointclouds
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_pointclouds
