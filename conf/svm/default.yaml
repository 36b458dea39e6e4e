# The linear SVM of the paper (Section 4.3): 10-fold stratified cross-validation repeated 3 times, on
# standardized features; every task that classifies takes it through its defaults list (/svm@_here_).
n_splits: 10
n_repeats: 3
seed: 0
scale: true                # standardize features inside each fold
C: 1.0
