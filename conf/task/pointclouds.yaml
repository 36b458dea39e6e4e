# Point clouds as first-class shapes (python run.py experiment=pointclouds): the paper's descriptors on
# meshes and on point clouds sampled from them, cross-representation retrieval, and LESI's kNN graph
# settings. Like the paper report it runs several descriptors and datasets, so the single `descriptor`
# and `dataset` groups are dropped; it makes its own representations (the `representation` group stays mesh).
defaults:
  - /dataset@datasets.tosca: tosca
  - /dataset@datasets.shrec07: shrec07
  - override /descriptor@_global_.descriptor: null
  - override /dataset@_global_.dataset: null
  - _self_
name: pointclouds
command: python run.py experiment=pointclouds   # how the report says it was made
descriptors: [shapedna, shapedna_normalized, cshapedna, gps, lesi]
n_points: [2000, 5000, 10000]   # point clouds of this many points per shape
method: uniform                 # uniform | poisson | vertices (see specdesc.sample_points)
seed: 0
surface_operator: robust        # what the cotangent descriptors read on point clouds
distance: euclidean
cross: true                     # point-cloud queries against the mesh database
figures: true
claim:                          # the paper's claim: this descriptor "is not limited to triangulated mesh structures"
  descriptor: lesi
knn_sweep:                      # a kNN-graph descriptor: neighbours x the rule for t, on one dataset's clouds
  descriptor: lesi
  dataset: tosca
  n_points: 5000
  n_neighbors: [6, 10, 20]
  t_rules: [dmax, median]
