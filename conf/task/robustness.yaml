# One descriptor on the clean and on the perturbed dataset (perturbation=noise|scale|downsample, or one of
# the SHREC'10 transformations at strengths 1-5: remesh, flips, sampling, noise5, shotnoise, holes, microholes,
# local_scale, partial, topology, scale5); each setting also queried against the clean shapes.
defaults:
  - /perturbation@_global_.perturbation: noise
  - _self_
name: robustness
distance: euclidean
figures: true
