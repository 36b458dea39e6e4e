# Every descriptor tuned the same way (python run.py experiment=tuning): each descriptor's declared search
# space (Descriptor.search_space; python -m specdesc describe NAME shows it) computed on every dataset in one
# pass, settings chosen by `metric` on one dataset and reported on another, the oracle beside them as an upper
# bound, the linear SVM by nested cross-validation, sensitivity figures, and proposed defaults.
defaults:
  - /svm@_here_: default                 # the outer loop: n_splits, n_repeats, seed, scale
  - /dataset@datasets.tosca: tosca
  - /dataset@datasets.shrec07: shrec07
  - /dataset@datasets.synthetic: synthetic
  - override /descriptor@_global_.descriptor: null
  - override /dataset@_global_.dataset: null
  - _self_
name: tune
command: python run.py experiment=tuning   # how the report says it was made
descriptors: null               # null: every registered descriptor
space: {}                       # axes replacing the declared ones: +task.space.hks.n_eigs=[15,30] (=null drops an axis)
metric: mAP                     # what a choice maximizes: mAP | FT | NN | ST | E | DCG
transfer:                       # (chosen on, reported on)
  - [tosca, shrec07]
  - [shrec07, tosca]
  - [synthetic, tosca]
  - [synthetic, shrec07]
default_from: [tosca, shrec07]  # a default changes where the choices on these two agree
nested_cv: true                 # true, false, or the datasets to run it on: [tosca]
inner_splits: 3                 # the inner cross-validation that chooses the setting and C
C_grid: [1.0, 0.1, 10.0]        # the first is the untuned C, which ties keep
figures: true
vocabulary:                     # where the fitted descriptors (bof, ssbof) learn for retrieval: the other dataset
  per_dataset: {tosca: shrec07, shrec07: tosca}   # a dataset not named here: a held-out split (conf/config.yaml)
