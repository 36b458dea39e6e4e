# The embedded default: generated tubes, 6 classes x 10 near-isometric variants (seconds to make).
name: synthetic
params:
  n_classes: 6
  per_class: 10
  seed: 0
  classes: null            # keep only these classes, e.g. dataset.params.classes=[capsule,cone]
