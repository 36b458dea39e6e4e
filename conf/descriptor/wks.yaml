# Wave kernel signature (Aubry, Schlickewei, Cremers 2011), global by mass-weighted quantiles at fixed log-energies.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: wks
operator: ${representation.surface_operator}  # cotangent on meshes, robust on point clouds; or any registered operator
params:
  n_eigs: 100
  n_energies: 8
  e_min: 1.5       # log of area-normalized eigenvalues (A l_i ~ 4 pi i: 4.5 to 1100)
  e_max: 7.0
  sigma: 0.4
  quantiles: [0.1, 0.25, 0.5, 0.75, 0.9]
