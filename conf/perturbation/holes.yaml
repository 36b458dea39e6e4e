# Geodesic disks cut out, each 1% of the area, each a topological disk, the components kept.
# Strengths 1-5 (SHREC'10): 1, 2, 4, 6, 8 holes.
name: holes
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
