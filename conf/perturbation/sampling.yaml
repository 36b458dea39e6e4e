# Quadric edge collapse (pymeshlab), topology kept: the generalized downsample.
# Strengths 1-5 (SHREC'10): 50%, 20%, 10%, 5%, 2.5% of the vertices kept.
name: sampling
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
