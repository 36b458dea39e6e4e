# Linear SVM, stratified k-fold cross-validation repeated (the paper's Table 2).
name: classification
n_splits: 10
n_repeats: 3
seed: 0
scale: true                # standardize features inside each fold
C: 1.0
compare_to: null           # a descriptor name: two-tailed paired t-test on one set of folds
figures: true              # confusion matrix
