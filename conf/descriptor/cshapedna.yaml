# cShape-DNA (Gao, Yu, Pang 2014): |DFT(A l_i - 4 pi i)|. Needs an area mass: cotangent or robust.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: cshapedna
operator: cotangent             # any registered operator: cotangent | graph | robust
params:
  n_eigs: 66
  n_coeffs: 33
