# Global scaling about the centroid, by f or 1/f (a coin per shape).
# Strengths 1-5 (SHREC'10): f = 1.25, 1.5, 2, 3, 4 (the paper's scale.yaml has its random factor set).
name: scale
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
