# Normalized Shape-DNA (the LESI paper's Table 2 variant): Shape-DNA divided by its first value.
name: shapedna_normalized
params:
  n_eigs: 33
  mass: voronoi
