# Vertices close in space (<= 5% of the diagonal) but far along the surface welded: parts touch.
# Strengths 1-5 (SHREC'10): 1, 2, 3, 4, 5 welds (each lowers V and the Euler characteristic by one); a pair
# qualifies when its distance along the surface is >= 4x its gap (and >= 0.1 sqrt(area)). TOSCA poses have few: a
# shape with fewer than asked fails its cell, reported.
name: topology
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
