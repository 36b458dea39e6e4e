# Each shape scaled by a factor drawn from the set (per-shape seeds from `seed`).
name: scale
settings:
  - {factors: [0.5, 0.875, 1.25, 1.625, 2.0]}
seed: 0
