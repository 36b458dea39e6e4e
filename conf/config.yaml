# python run.py [descriptor=NAME] [descriptor.operator=cotangent|graph|robust] [dataset=NAME]
#               [representation=mesh|pointcloud]
#               [task=retrieval|classification|robustness [perturbation=noise|scale|downsample]]
#               [compute=...] [experiment=paper|descriptors|pointclouds|robustness_benchmark|tuning, each also _quick]
defaults:
  - _self_                   # first, so that presets (experiment=...) can set hydra's run folder
  - descriptor: lesi
  - dataset: synthetic
  - representation: mesh     # representation=pointcloud samples every shape (representation.n_points=5000)
  - task: retrieval          # task=robustness brings the perturbation group (default noise)
  - compute: default
  - paths: default
  - experiment: null          # presets: paper, descriptors, pointclouds, robustness_benchmark, tuning (and each _quick)

vocabulary:                  # where fitted descriptors (bof, ssbof) learn for retrieval: never the database
  source: split              # split: a stratified held-out part of the dataset; or another dataset (shrec07)
  fraction: 0.5              # split: each class's share that goes to the vocabulary
  seed: 0
  per_dataset: {}            # dataset -> source, for reports over several ({tosca: shrec07})
  params: {}                 # the other dataset's parameters, when it is built by name
                             # (the SVM always fits inside each training fold; the benchmark on clean shapes)

plugins: []                  # modules imported first (plugins=[my_descriptors]): their descriptors, operators,
                             # datasets and transformations are selectable without a yaml

hydra:
  run:
    dir: ${paths.output}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${task.name}_${oc.select:descriptor.name,all}_${specdesc.operator:${oc.select:descriptor.name,''},${oc.select:descriptor.operator,''},${oc.select:representation.name,mesh}}_${oc.select:dataset.name,all}
  sweep:
    dir: ${paths.output}/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${task.name}_${oc.select:descriptor.name,all}_${specdesc.operator:${oc.select:descriptor.name,''},${oc.select:descriptor.operator,''},${oc.select:representation.name,mesh}}_${oc.select:dataset.name,all}
  job:
    chdir: false
  callbacks:
    sweep_summary:           # a multirun with failed jobs lists them and exits non-zero
      _target_: experiments.runner.SweepSummary
