# Regenerate the paper's tables and figures into one folder with report.md (python run.py experiment=paper).
name: paper
datasets: [tosca, shrec07]          # retrieval (Table 1) and PCA figures (Figures 3-4)
mcgill_root: null                   # the McGill articulated set in its published layout, when available
descriptors: [shapedna, shapedna_normalized, cshapedna, gps, lesi]
svm_dataset: shrec07                # Table 2 and Figure 11 (McGill when mcgill_root is set)
n_splits: 10
n_repeats: 3
seed: 0
scale: true
figure2: {dataset: shrec07, label: teddy, factor: 0.7}
robustness:
  dataset: tosca
  descriptors: [shapedna, cshapedna, gps, lesi]
  perturbations:
    noise: {settings: [{level: 0.005}, {level: 0.01}, {level: 0.02}], seed: 0}
    scale: {settings: [{factors: [0.5, 0.875, 1.25, 1.625, 2.0]}], seed: 0}
    downsample: {settings: [{fraction: 0.2}], seed: 0}
synthetic: {n_classes: 6, per_class: 8, seed: 0}   # used when a dataset list names synthetic
