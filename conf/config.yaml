# python run.py [descriptor=NAME] [dataset=NAME] [task=retrieval|classification|robustness]
#               [perturbation=noise|scale|downsample] [compute=...] [experiment=paper]
defaults:
  - descriptor: lesi
  - dataset: synthetic
  - task: retrieval
  - perturbation: noise     # used by task=robustness
  - compute: default
  - paths: default
  - experiment: null          # presets: experiment=paper, experiment=paper_quick
  - _self_

hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${task.name}_${descriptor.name}_${dataset.name}
  sweep:
    dir: ${paths.output}/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${task.name}_${descriptor.name}_${dataset.name}
  job:
    chdir: false
