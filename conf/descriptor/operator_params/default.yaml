# Every registered operator's parameters (python -m specdesc list). null takes the operator's own
# default; the descriptor passes its operator only the ones set, and one its operator lacks is an error.
mass: null             # cotangent: voronoi (default) | barycentric | full
t: null                # graph: heat-kernel width t (default 2 * dmax^2, Bashiri et al. eq. 7)
mollify_factor: null   # robust: intrinsic mollification, relative to the mean edge length (default 1e-5)
