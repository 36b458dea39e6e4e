# Scale-invariant HKS (Bronstein and Kokkinos 2010): |DFT(d/dtau log HKS(alpha^tau))|, global by mean and quantiles.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: sihks
operator: ${representation.surface_operator}  # cotangent on meshes, robust on point clouds; or any registered operator
params:
  n_eigs: 100
  alpha: 2.0
  tau_min: -7.0    # t = alpha^tau from 0.008 to 2 (times of a unit-area shape)
  tau_max: 1.0
  n_tau: 33
  n_freqs: 6
  quantiles: [0.1, 0.25, 0.5, 0.75, 0.9]
