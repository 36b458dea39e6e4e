# Landmark Isomap (de Silva and Tenenbaum 2003): the leading MDS eigenvalues of landmark geodesics, over the first.
defaults:
  - operator_params: default   # descriptor.operator_params.n_neighbors=10 (point clouds)
  - _self_
name: isomap
operator: graph                 # the geodesics run over the graph operator's neighbourhood: graph only
params:
  n_eigs: 33
  n_landmarks: 100  # geodesic farthest-point samples from the vertex farthest from the centroid
