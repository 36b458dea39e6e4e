# The SHREC'10 robustness benchmark (python run.py experiment=robustness_benchmark [dataset=NAME]): every
# descriptor against transformed shapes at five strengths, queried against the clean database.
defaults:
  - override /descriptor@_global_.descriptor: null
  - _self_
name: robustness_benchmark
command: python run.py experiment=robustness_benchmark   # how the report says it was made
descriptors: [shapedna, shapedna_normalized, cshapedna, gps, lesi]   # null: every registered descriptor
settings: {shapedna: paper, shapedna_normalized: paper}  # descriptor -> the named setting its rows run with (the paper's, where a default moved on)
variants:          # more rows: label -> {name, params, only: [transformations] (default all)}
  "GPS (vertex sampling)": {name: gps, params: {sampling: vertex}}
  "LESI d=66": {name: lesi, params: {n_eigs: 66}, only: [sampling]}
  "LESI d=100": {name: lesi, params: {n_eigs: 100}, only: [sampling]}
# conf/perturbation yamls whose settings are strengths 1-5 (noise5 and scale5: noise and scale at five strengths)
transformations: [remesh, flips, sampling, noise5, shotnoise, holes, microholes, local_scale, partial, topology,
                  scale5]
strengths: [1, 2, 3, 4, 5]
claims:            # the paper's claims the report weighs, and who they are about
  triangulation:   # the descriptor is robust to the triangulation, the others are not
    descriptor: lesi
    against: [shapedna, shapedna_normalized, cshapedna, gps]
    transformations: [remesh, flips]   # they change the triangulation and leave the surface
  output_size:     # "could also be improved by increasing the size of the output vector" (rows differing in n_eigs)
    descriptor: lesi
    transformation: sampling
  measure:         # the area measure against vertex sampling (the variants of one descriptor)
    descriptor: gps
    transformation: noise
distance: euclidean
figures: true
picture_strengths: [1, 3, 5]   # the report draws its smallest shape under every transformation at these ([] : none)
