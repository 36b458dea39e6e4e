# Vertices close in space (<= 5% of the diagonal) but far along the surface welded: parts touch.
# Strengths 1-5 (SHREC'10): 1, 2, 4, 8, 16 welds (each lowers V and the Euler characteristic by one).
name: topology
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
