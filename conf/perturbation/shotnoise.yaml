# Shot noise: a fraction of the vertices moved +-5% of the bounding-box diagonal along their normals.
# Strengths 1-5 (SHREC'10): 0.2%, 0.5%, 1%, 2%, 5% of the vertices.
name: shotnoise
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
