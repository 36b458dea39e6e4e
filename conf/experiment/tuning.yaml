# @package _global_
# Every descriptor tuned on one dataset and reported on another (python run.py experiment=tuning).
defaults:
  - override /task: tune
hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_tuning
