# A new triangulation of the same surface: quadric edge collapse (after midpoint splits where the input is coarse) to a vertex count set by the area.
# Strengths 1-5 (SHREC'10): target edge length 0.010, 0.014, 0.020, 0.028, 0.040 x sqrt(area) (about 11.5k, 5.9k, 2.9k, 1.5k, 720 vertices, whatever the input mesh).
name: remesh
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
