# Shape-DNA (Reuter et al. 2006): first nonzero cotangent eigenvalues.
name: shapedna
params:
  n_eigs: 33
  normalize: none   # none | first | area | volume | reweight
  mass: voronoi     # voronoi | barycentric | full
