# A plane cuts away part of the surface; the largest remaining piece is kept.
# Strengths 1-5 (SHREC'10): 5%, 10%, 20%, 30%, 40% of the area cut away.
name: partial
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
