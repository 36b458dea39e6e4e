# Vertices moved along their normals by U(-L, L) x the bounding-box diagonal; one row per level.
name: noise
settings:
  - {level: 0.005}
  - {level: 0.01}
  - {level: 0.02}
seed: 0
