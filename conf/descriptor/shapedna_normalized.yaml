# Normalized Shape-DNA (the LESI paper's Table 2 variant): Shape-DNA divided by its first value.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: shapedna_normalized
operator: cotangent             # any registered operator: cotangent | graph | robust
params:
  n_eigs: 33
