# Regenerate the paper's tables and figures into one folder with report.md (python run.py experiment=paper).
# Its datasets and perturbations are the groups' own configs (conf/dataset, conf/perturbation), placed here
# through the defaults list; it runs several descriptors and datasets, so the single `descriptor` and
# `dataset` groups are dropped: choose with task.descriptors=[...] and ~task.datasets.NAME instead.
defaults:
  - /svm@_here_: default                 # n_splits, n_repeats, seed, scale, C
  - /dataset@datasets.tosca: tosca                    # Table 1 (retrieval) and Figure 3 (PCA)
  - /dataset@datasets.shrec07_mcgill: shrec07_mcgill  # McGill's rows of Table 1, Figure 4, Table 2
  - /dataset@datasets.shrec07: shrec07                # all 20 classes: a table of its own
  - /perturbation@robustness.perturbations.noise: noise            # Figures 5 and 8
  - /perturbation@robustness.perturbations.scale: scale            # Figures 6 and 9
  - /perturbation@robustness.perturbations.downsample: downsample  # Figures 7 and 10
  - override /descriptor@_global_.descriptor: null
  - override /dataset@_global_.dataset: null
  - _self_
name: paper
mcgill_root: null                   # the real McGill articulated set in its published layout, when available
descriptors: [shapedna, shapedna_normalized, cshapedna, gps, lesi]
settings: {shapedna: paper, shapedna_normalized: paper}  # descriptor -> the named setting it runs with here (the paper's, where a
                                    # tuned default moved away from it: python -m specdesc list names them)
thumbnails: true                    # one shape of each class of each dataset, drawn
svm_dataset: shrec07_mcgill         # Table 2 and Figure 11 (McGill when mcgill_root is set)
reference: lesi                     # Table 2's t-tests are against it, Figure 11 is its confusion matrix
pca_figures: {tosca: 3, shrec07_mcgill: 4, mcgill: 4}   # the paper's figure number of each dataset's PCA
figure2:                            # one shape and its copy scaled by factor: a row per descriptor
  dataset: shrec07
  label: teddy
  factor: 0.7
  rows:
    - {descriptor: lesi, params: {normalize: false}, title: LESI (graph Laplacian)}
    - {descriptor: shapedna, params: {normalize: none}, title: Shape-DNA (cotangent)}
  note: >-
    LESI's heat-kernel width scales with the mesh, so its spectrum does not change; Shape-DNA's is multiplied
    by 1/factor^2, which the log normalization removes.
robustness:
  dataset: tosca
  descriptors: [shapedna, cshapedna, gps, lesi]
  first_figures: [5, 8]             # the first perturbation's PCA and distance figures; the next ones follow
published:                          # Bashiri et al.'s values, which the tables stand beside
  datasets:                         # our dataset -> the paper's whose values it stands beside, and its label
    tosca: {values: tosca, label: TOSCA}
    mcgill: {values: mcgill, label: McGill}
    shrec07_mcgill: {values: mcgill, label: "McGill (stand-in: SHREC'07's 7 McGill classes)"}
  table1:                           # retrieval, per dataset and descriptor
    tosca:
      shapedna: {NN: 1.0000, FT: 0.8091, ST: 0.9391, E: 0.4486, DCG: 0.9584}
      cshapedna: {NN: 0.9474, FT: 0.7748, ST: 0.8984, E: 0.4748, DCG: 0.9241}
      gps: {NN: 0.4868, FT: 0.4244, ST: 0.6320, E: 0.3614, DCG: 0.6787}
      lesi: {NN: 0.8684, FT: 0.8456, ST: 0.9430, E: 0.4860, DCG: 0.9244}
    mcgill:
      shapedna: {NN: 0.7922, FT: 0.3452, ST: 0.4977, E: 0.3411, DCG: 0.7192}
      cshapedna: {NN: 0.7882, FT: 0.3943, ST: 0.5483, E: 0.3852, DCG: 0.7470}
      gps: {NN: 0.3843, FT: 0.2508, ST: 0.4066, E: 0.2588, DCG: 0.6020}
      lesi: {NN: 0.9647, FT: 0.7046, ST: 0.8739, E: 0.6644, DCG: 0.9251}
  table2:                           # linear SVM, McGill, 10-fold CV x 3, accuracy in percent
    shapedna: 21.02
    shapedna_normalized: 90.60
    cshapedna: 71.37
    gps: 50.11
    lesi: 95.69
