# Quadric edge collapse (pymeshlab) to a fraction of the vertices, topology preserved.
name: downsample
settings:
  - {fraction: 0.2}
seed: 0
