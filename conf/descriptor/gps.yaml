# GPS (Rustamov 2007): D2 distributions of the GPS embedding by pairs of concentric shells.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: gps
operator: ${representation.surface_operator}  # cotangent on meshes, robust on point clouds; or any registered operator
params:
  n_eigs: 15
  n_shells: 4
  n_bins: 16
  n_samples: 1024
  sampling: area   # area | vertex: how the distance histograms draw vertices
  seed: 0
