# cShape-DNA (Gao, Yu, Pang 2014): |DFT(A l_i - 4 pi i)|.
name: cshapedna
params:
  n_eigs: 66
  n_coeffs: 33
  mass: voronoi
