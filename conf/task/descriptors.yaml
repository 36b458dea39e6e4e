# Every registered descriptor side by side (python run.py experiment=descriptors): retrieval with mAP,
# the SVM with paired t-tests against the reference, precision-recall curves, time per shape.
defaults:
  - /svm@_here_: default                 # n_splits, n_repeats, seed, scale, C
  - /dataset@datasets.tosca: tosca
  - /dataset@datasets.shrec07: shrec07
  - override /descriptor@_global_.descriptor: null
  - override /dataset@_global_.dataset: null
  - _self_
name: descriptors
command: python run.py experiment=descriptors   # how the report says it was made
descriptors: null               # null: every registered descriptor (python -m specdesc list)
reference: lesi                 # the paired t-tests are against it
distances: {shapedna: wesd, gps: chi2}   # a second retrieval row with the distance each reads best
figures: true
timing_shapes_per_class: 1      # each descriptor alone, cold, on the first shape of each class (0: off)
variants:                       # more rows: key -> {name, params}; kept when task.descriptors is null or names `name`
  bof_wks: {name: bof, params: {signature: wks, n_eigs: 100}}
  ssbof_wks: {name: ssbof, params: {signature: wks, n_eigs: 100}}
vocabulary:                     # where the fitted descriptors (bof, ssbof) learn for retrieval: the other dataset
  per_dataset: {tosca: shrec07, shrec07: tosca}   # a dataset not named here: a held-out split (conf/config.yaml)
