# Every vertex moved along its normal by U(-L, L) x the bounding-box diagonal.
# Strengths 1-5 (SHREC'10): L = 0.001, 0.0025, 0.005, 0.01, 0.02 (the paper's noise.yaml has its three levels, strengths 3-5).
name: noise
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
