# Every registered operator's parameters (python -m specdesc list). null takes the operator's own
# default; the descriptor passes its operator only the ones set, and one its operator lacks is an error.
# A parameter of one kind of shape only (n_neighbors: point clouds) is ignored on the other.
mass: null             # cotangent: voronoi (default) | barycentric | full
t: null                # graph: heat-kernel width t (default from t_rule)
t_rule: null           # graph: dmax (default; t = 2 dmax^2, Bashiri et al. eq. 7) | median (t = 2 median^2)
alpha: null            # graph: the diffusion-map normalization W_a = Q^-a W Q^-a (default 0: LESI's operator)
n_neighbors: null      # point clouds: the kNN graph's k (graph and lle, default 10), robust's neighbours (default 30)
reg: null              # lle: regularization of the local Gram matrices, relative to their trace (default 1e-3)
mollify_factor: null   # robust: intrinsic mollification, relative to the mean edge length (default 1e-5)
