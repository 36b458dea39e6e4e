# Random edge flips (vertices stay, connectivity changes; no flip folds a face).
# Strengths 1-5 (SHREC'10): 2.5%, 5%, 10%, 15%, 20% of the edges flipped.
name: flips
settings:
  - {strength: 1}
  - {strength: 2}
  - {strength: 3}
  - {strength: 4}
  - {strength: 5}
seed: 0
