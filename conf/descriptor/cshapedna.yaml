# cShape-DNA (Gao, Yu, Pang 2014): |DFT(A l_i - 4 pi i)|. Needs an area mass: cotangent or robust.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: cshapedna
operator: ${representation.surface_operator}  # cotangent on meshes, robust on point clouds; or any registered operator
params:
  n_eigs: 66
  n_coeffs: 33
