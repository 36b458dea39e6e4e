# Shape-DNA (Reuter et al. 2006): first nonzero cotangent eigenvalues.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: shapedna
operator: cotangent             # any registered operator: cotangent | graph | robust
params:
  n_eigs: 33
  normalize: none   # none | first | area | volume | reweight (area, volume: cotangent or robust)
