# @package _global_
# The whole paper: Tables 1-2 and Figures 2-11 into one report (python run.py experiment=paper).
defaults:
  - override /task: paper
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_paper
