# Regenerate the paper's tables and figures into one folder with report.md (python run.py experiment=paper).
# Its datasets and perturbations are the groups' own configs (conf/dataset, conf/perturbation), placed here
# through the defaults list; it runs several descriptors and datasets, so the single `descriptor` and
# `dataset` groups are dropped: choose with task.descriptors=[...] and ~task.datasets.NAME instead.
defaults:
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
svm_dataset: shrec07_mcgill         # Table 2 and Figure 11 (McGill when mcgill_root is set)
n_splits: 10
n_repeats: 3
seed: 0
scale: true
figure2: {dataset: shrec07, label: teddy, factor: 0.7}
robustness:
  dataset: tosca
  descriptors: [shapedna, cshapedna, gps, lesi]
