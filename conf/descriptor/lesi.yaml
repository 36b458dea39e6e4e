# LESI (Bashiri et al.): heat-kernel graph Laplacian spectrum, log-normalized.
name: lesi
params:
  n_eigs: 33        # nonzero eigenvalues kept (the paper's d)
  normalize: true   # log(l_i) - log(l_1); false gives the raw spectrum
  t: null           # heat-kernel width; null means 2 * dmax^2
