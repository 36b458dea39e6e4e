# Heat trace (NetLSD's heat trace signature, Tsitsulin et al. 2018): Z(t) = sum exp(-t A l_i) at fixed times.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: heat_trace
operator: ${representation.surface_operator}  # cotangent on meshes, robust on point clouds; or any registered operator
params:
  n_eigs: 100
  n_times: 16
  t_min: 0.01      # times of a unit-area shape (the eigenvalues are area-normalized on cotangent, robust)
  t_max: 1.0
  normalization: none   # none | empty (/ n) | complete (/ (1 + (n - 1) e^-t)), NetLSD's
