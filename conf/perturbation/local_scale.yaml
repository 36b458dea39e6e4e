# One geodesic neighbourhood (radius 0.2 x sqrt(area)) grown about its centroid with a smooth falloff.
# Strengths 1-5 (SHREC'10): factor 1.2, 1.4, 1.6, 1.8, 2.0 at its core.
name: local_scale
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
