# Linear SVM, stratified k-fold cross-validation repeated (the paper's Table 2).
defaults:
  - /svm@_here_: default   # n_splits, n_repeats, seed, scale, C
  - _self_
name: classification
compare_to: null           # a descriptor name: corrected resampled t-test on the same folds
figures: true              # confusion matrix
