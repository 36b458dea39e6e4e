# One descriptor on the clean and on the perturbed dataset (perturbation=noise|scale|downsample).
name: robustness
distance: euclidean
figures: true
