# Normalized Shape-DNA (the LESI paper's Table 2 variant): Shape-DNA divided by its first value.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: shapedna_normalized
operator: ${representation.surface_operator}  # cotangent on meshes, robust on point clouds; or any registered operator
params:
  n_eigs: 33
