# Diffusion map (Coifman and Lafon 2006): LESI's graph with W_a = Q^-a W Q^-a, log-normalized spectrum.
defaults:
  - operator_params: default   # descriptor.operator_params.n_neighbors=30, ...
  - _self_
name: diffusion_map
operator: graph                 # the operator needs the alpha parameter: graph
params:
  n_eigs: 33
  alpha: 1.0        # 0 is LESI's operator; 1 removes the sampling density (with a kernel that decays)
  t_rule: dmax      # median lets alpha act (point clouds) but nearly disconnects meshes with long edges
  normalize: true
