# LESI (Bashiri et al.): heat-kernel graph Laplacian spectrum, log-normalized.
defaults:
  - operator_params: default   # descriptor.operator_params.mass=barycentric, ...
  - _self_
name: lesi
operator: graph                 # any registered operator: cotangent | graph | robust
params:
  n_eigs: 33        # nonzero eigenvalues kept (the paper's d)
  normalize: true   # log(l_i) - log(l_1); false gives the raw spectrum
