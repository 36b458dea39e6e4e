# Shape-DNA (Reuter et al. 2006): first nonzero cotangent eigenvalues.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: shapedna
operator: ${representation.surface_operator}  # cotangent on meshes, robust on point clouds; or any registered operator
params:
  n_eigs: 33
  normalize: none   # none | first | area | volume | reweight (area, volume: cotangent or robust)
