"""Linear-SVM classification with repeated stratified cross-validation, and a paired t-test.

As in the LESI paper (Section 4.3): a linear multi-class SVM, 10-fold cross-validation repeated 3
times, mean accuracy; and a two-tailed paired t-test of two descriptors on one set of 10 folds (the
same splits for both), to keep the folds independent.
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy import stats
from sklearn.metrics import confusion_matrix
from sklearn.model_selection import RepeatedStratifiedKFold, StratifiedKFold
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC

from ..errors import SpecdescError


def make_classifier(*, scale: bool = True, C: float = 1.0):
    """A linear SVM (libsvm, one-vs-one), after per-feature standardization when ``scale``."""
    svm = SVC(kernel="linear", C=C)
    return make_pipeline(StandardScaler(), svm) if scale else svm


def _fold_accuracies(X, y, splits, scale, C):
    classes = np.unique(y)
    accs, cm = [], np.zeros((len(classes), len(classes)), dtype=np.int64)
    for train, test in splits:
        clf = make_classifier(scale=scale, C=C).fit(X[train], y[train])
        pred = clf.predict(X[test])
        accs.append(float(np.mean(pred == y[test])))
        cm += confusion_matrix(y[test], pred, labels=classes)
    return np.array(accs), cm, classes


def cross_validate(X, y, *, n_splits: int = 10, n_repeats: int = 3, seed: int = 0, scale: bool = True,
                   C: float = 1.0) -> dict:
    """Repeated stratified k-fold accuracy of a linear SVM.

    Returns
    -------
    dict with ``accuracy_mean``, ``accuracy_std`` (over all folds of all repeats),
    ``fold_accuracies`` (n_repeats * n_splits, repeat-major), ``confusion`` (summed over all
    repeats, rows = true class) and ``classes``.
    """
    X = np.asarray(X, dtype=np.float64)
    y = np.asarray(y)
    _check(X, y, n_splits)
    cv = RepeatedStratifiedKFold(n_splits=n_splits, n_repeats=n_repeats, random_state=seed)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="The least populated class", category=UserWarning)
        accs, cm, classes = _fold_accuracies(X, y, cv.split(X, y), scale, C)
    return {
        "accuracy_mean": float(accs.mean()),
        "accuracy_std": float(accs.std(ddof=1)) if len(accs) > 1 else 0.0,
        "fold_accuracies": accs.tolist(),
        "confusion": cm.tolist(),
        "classes": [str(c) for c in classes],
        "n_splits": n_splits,
        "n_repeats": n_repeats,
    }


def paired_ttest(X1, X2, y, *, n_splits: int = 10, seed: int = 0, scale: bool = True, C: float = 1.0) -> dict:
    """Two-tailed paired t-test of two feature matrices (same shapes, same order) on one set of folds.

    Returns ``t``, ``p``, and both per-fold accuracy lists. A ``p`` of NaN means the two accuracy
    vectors are identical on every fold (the test is undefined).
    """
    X1, X2, y = np.asarray(X1, float), np.asarray(X2, float), np.asarray(y)
    if len(X1) != len(X2) or len(X1) != len(y):
        raise SpecdescError("paired t-test needs both descriptors on the same shapes")
    _check(X1, y, n_splits)
    with warnings.catch_warnings():  # a class smaller than n_splits is fine: its shapes spread over fewer folds
        warnings.filterwarnings("ignore", message="The least populated class", category=UserWarning)
        splits = list(StratifiedKFold(n_splits=n_splits, shuffle=True, random_state=seed).split(X1, y))
        a1, _, _ = _fold_accuracies(X1, y, splits, scale, C)
        a2, _, _ = _fold_accuracies(X2, y, splits, scale, C)
    with np.errstate(invalid="ignore", divide="ignore"):
        res = stats.ttest_rel(a1, a2)
    return {"t": float(res.statistic), "p": float(res.pvalue), "accuracies_a": a1.tolist(),
            "accuracies_b": a2.tolist(), "n_splits": n_splits}


def _check(X, y, n_splits):
    if X.ndim != 2 or len(X) != len(y):
        raise SpecdescError(f"features {X.shape} and labels ({len(y)},) do not match")
    _, counts = np.unique(y, return_counts=True)
    if len(counts) < 2:
        raise SpecdescError("classification needs at least two classes")
    if counts.max() < n_splits:
        raise SpecdescError(f"{n_splits}-fold cross-validation needs a class with at least {n_splits} shapes")
