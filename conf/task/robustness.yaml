# One descriptor on the clean and on the perturbed dataset (perturbation=noise|scale|downsample).
defaults:
  - /perturbation@_global_.perturbation: noise
  - _self_
name: robustness
distance: euclidean
figures: true
