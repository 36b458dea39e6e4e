# Single triangles removed, no two sharing a vertex: every one a hole of its own.
# Strengths 1-5 (SHREC'10): 0.5%, 1%, 2%, 4%, 6% of the triangles.
name: microholes
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
