# Heat kernel signature (Sun, Ovsjanikov, Guibas 2009), global by mass-weighted quantiles at fixed times.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: hks
operator: ${representation.surface_operator}  # cotangent on meshes, robust on point clouds; or any registered operator
params:
  n_eigs: 100
  n_times: 8
  t_min: 0.01      # times of a unit-area shape
  t_max: 1.0
  quantiles: [0.1, 0.25, 0.5, 0.75, 0.9]
