"""Linear-SVM classification with repeated stratified cross-validation, and paired comparisons.

As in the LESI paper (Section 4.3): a linear multi-class SVM, 10-fold cross-validation repeated 3
times, mean accuracy. Two descriptors are compared on the same folds by the corrected resampled
t-test (Nadeau and Bengio 2003): the folds' training sets overlap, so their accuracy differences
are not independent, and the plain paired t-test over them is overconfident (two descriptors at
100% against one at 98-99% get p ~ 0.001 from ten folds). The variance of the mean difference is
inflated by ``n_test / n_train``: ``t = mean(d) / sqrt((1/J + n_test/n_train) var(d))`` over the ``J``
folds of all repeats, ``J - 1`` degrees of freedom. Several comparisons in one table are adjusted
together by Holm's step-down method (:func:`holm`).

References
----------
Nadeau, C., Bengio, Y. "Inference for the generalization error." Machine Learning 52, 239-281 (2003).
Holm, S. "A simple sequentially rejective multiple test procedure." Scand. J. Statist. 6, 65-70 (1979).

libsvm's iterations are capped (:data:`MAX_ITER` per class pair). Unbounded, libsvm can cycle
forever on a degenerate pair: on SHREC'07, LESI with 100 eigenvalues (``t_rule=dmax``), C = 10 and
one inner training fold of the tuning report's nested cross-validation, the bearing-vs-mech pair ran
10^7 iterations (and 10 minutes in the report) without reaching tolerance, its training accuracy the
same after 10^5 iterations as after 10^7; the slowest pair that converged in that fold took 7,253
and the median 60. A fit that stops at the cap is counted, never hidden: ``n_capped`` in every
result.
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy import stats
from sklearn.metrics import confusion_matrix
from sklearn.model_selection import RepeatedStratifiedKFold
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.exceptions import ConvergenceWarning
from sklearn.svm import SVC

from ..errors import SpecdescError


#: libsvm's iteration cap per class pair (see the module docstring); a fit that reaches it is counted
MAX_ITER = 100_000


def make_classifier(*, scale: bool = True, C: float = 1.0, max_iter: int | None = None):
    """A linear SVM (libsvm, one-vs-one; at most ``max_iter`` iterations per class pair, default
    :data:`MAX_ITER`, -1: no cap), after per-feature standardization when ``scale``."""
    svm = SVC(kernel="linear", C=C, max_iter=MAX_ITER if max_iter is None else max_iter)
    return make_pipeline(StandardScaler(), svm) if scale else svm


def fit_classifier(X, y, *, scale: bool = True, C: float = 1.0):
    """``(fitted classifier, capped)``: :func:`make_classifier` fitted on ``X, y``; ``capped`` says
    whether libsvm stopped at :data:`MAX_ITER` on some class pair before reaching its tolerance."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ConvergenceWarning)
        clf = make_classifier(scale=scale, C=C).fit(X, y)
    capped = False
    for w in caught:
        if issubclass(w.category, ConvergenceWarning):
            capped = True
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return clf, capped


def _fold_accuracies(X, y, splits, scale, C):
    classes = np.unique(y)
    accs, cm, capped = [], np.zeros((len(classes), len(classes)), dtype=np.int64), 0
    for train, test in splits:
        clf, cap = fit_classifier(X[train], y[train], scale=scale, C=C)
        capped += cap
        pred = clf.predict(X[test])
        accs.append(float(np.mean(pred == y[test])))
        cm += confusion_matrix(y[test], pred, labels=classes)
    return np.array(accs), cm, classes, capped


def cross_validate(X, y, *, n_splits: int = 10, n_repeats: int = 3, seed: int = 0, scale: bool = True,
                   C: float = 1.0) -> dict:
    """Repeated stratified k-fold accuracy of a linear SVM.

    Returns
    -------
    dict with ``accuracy_mean``, ``accuracy_std`` (over all folds of all repeats),
    ``fold_accuracies`` (n_repeats * n_splits, repeat-major), ``confusion`` (summed over all
    repeats, rows = true class), ``classes`` and ``n_capped`` (the fits that stopped at
    :data:`MAX_ITER`).
    """
    X = np.asarray(X, dtype=np.float64)
    y = np.asarray(y)
    _check(X, y, n_splits)
    cv = RepeatedStratifiedKFold(n_splits=n_splits, n_repeats=n_repeats, random_state=seed)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="The least populated class", category=UserWarning)
        accs, cm, classes, capped = _fold_accuracies(X, y, cv.split(X, y), scale, C)
    return {
        "accuracy_mean": float(accs.mean()),
        "accuracy_std": float(accs.std(ddof=1)) if len(accs) > 1 else 0.0,
        "fold_accuracies": accs.tolist(),
        "confusion": cm.tolist(),
        "classes": [str(c) for c in classes],
        "n_splits": n_splits,
        "n_repeats": n_repeats,
        "n_capped": int(capped),
    }


def paired_ttest(X1, X2, y, *, n_splits: int = 10, n_repeats: int = 3, seed: int = 0, scale: bool = True,
                 C: float = 1.0) -> dict:
    """Two-tailed corrected resampled t-test of two feature matrices (same shapes, same order) on one
    set of repeated stratified folds (Nadeau and Bengio 2003; see the module docstring).

    Returns
    -------
    dict with ``t``, ``p``, ``mean_difference`` (accuracy of ``X1`` minus that of ``X2``), both
    per-fold accuracy lists (repeat-major), ``n_splits``, ``n_repeats``, ``n_capped`` (fits of either
    side that stopped at :data:`MAX_ITER`) and ``test``. A ``p`` of NaN
    means the two accuracy vectors are identical on every fold (the test is undefined).
    """
    X1, X2, y = np.asarray(X1, float), np.asarray(X2, float), np.asarray(y)
    if len(X1) != len(X2) or len(X1) != len(y):
        raise SpecdescError("paired t-test needs both descriptors on the same shapes")
    _check(X1, y, n_splits)
    cv = RepeatedStratifiedKFold(n_splits=n_splits, n_repeats=n_repeats, random_state=seed)
    with warnings.catch_warnings():  # a class smaller than n_splits is fine: its shapes spread over fewer folds
        warnings.filterwarnings("ignore", message="The least populated class", category=UserWarning)
        splits = list(cv.split(X1, y))
        a1, _, _, c1 = _fold_accuracies(X1, y, splits, scale, C)
        a2, _, _, c2 = _fold_accuracies(X2, y, splits, scale, C)
    n_test = float(np.mean([len(te) for _, te in splits]))
    t, p = corrected_resampled_t(a1 - a2, n_test / (len(y) - n_test))
    return {"t": t, "p": p, "mean_difference": float(np.mean(a1 - a2)), "accuracies_a": a1.tolist(),
            "accuracies_b": a2.tolist(), "n_splits": n_splits, "n_repeats": n_repeats, "n_capped": int(c1 + c2),
            "test": "corrected resampled t-test (Nadeau and Bengio 2003)"}


def corrected_resampled_t(d, test_over_train: float) -> tuple[float, float]:
    """(t, two-sided p) of the per-fold differences ``d`` by Nadeau and Bengio's corrected resampled
    t-test: ``t = mean(d) / sqrt((1/J + test_over_train) var(d))`` with ``J - 1`` degrees of freedom.
    NaN, NaN when the differences do not vary (equal on every fold)."""
    d = np.asarray(d, dtype=np.float64)
    J = len(d)
    var = float(np.var(d, ddof=1)) if J > 1 else 0.0
    if not var > 0:
        return float("nan"), float("nan")
    t = float(np.mean(d) / np.sqrt((1.0 / J + test_over_train) * var))
    return t, float(2 * stats.t.sf(abs(t), J - 1))


def holm(pvalues) -> list[float]:
    """Holm's step-down adjusted p-values, in the order given (NaN stays NaN and is not counted):
    the i-th smallest of m is multiplied by ``m - i + 1``, made monotone, capped at 1."""
    p = np.asarray(pvalues, dtype=np.float64)
    out = np.full(len(p), np.nan)
    ok = np.flatnonzero(np.isfinite(p))
    m = len(ok)
    order = ok[np.argsort(p[ok], kind="stable")]
    running = 0.0
    for i, j in enumerate(order):
        running = max(running, min(1.0, (m - i) * p[j]))
        out[j] = running
    return out.tolist()


def _check(X, y, n_splits):
    if X.ndim != 2 or len(X) != len(y):
        raise SpecdescError(f"features {X.shape} and labels ({len(y)},) do not match")
    _, counts = np.unique(y, return_counts=True)
    if len(counts) < 2:
        raise SpecdescError("classification needs at least two classes")
    if counts.max() < n_splits:
        raise SpecdescError(f"{n_splits}-fold cross-validation needs a class with at least {n_splits} shapes")


def classify(fs, *, n_splits: int = 10, n_repeats: int = 3, seed: int = 0, scale: bool = True, C: float = 1.0) -> dict:
    """:func:`cross_validate` of a :class:`~specdesc.features.FeatureSet` (its rows and labels)."""
    return cross_validate(fs.X, fs.labels, n_splits=n_splits, n_repeats=n_repeats, seed=seed, scale=scale, C=C)


def compare(a, b, *, n_splits: int = 10, n_repeats: int = 3, seed: int = 0, scale: bool = True, C: float = 1.0) -> dict:
    """:func:`paired_ttest` of FeatureSet ``a`` against ``b`` on the shapes both hold, in one order
    (``against``: ``b``'s descriptor; ``n_shapes``: how many)."""
    from ..features import align

    a, b = align(a, b)
    tt = paired_ttest(a.X, b.X, a.labels, n_splits=n_splits, n_repeats=n_repeats, seed=seed, scale=scale, C=C)
    return {"against": b.descriptor, "n_shapes": a.n_shapes, **tt}


def check_folds(labels, n_splits: int, what: str = "the dataset") -> None:
    """Refuse, before anything is computed, a fold count the classes of ``labels`` cannot fill."""
    from collections import Counter

    sizes = Counter(labels)
    if len(sizes) < 2 or max(sizes.values()) < n_splits:
        biggest = max(sizes.values()) if sizes else 0
        raise SpecdescError(
            f"{n_splits}-fold cross-validation needs two classes and one with at least {n_splits} shapes; the largest "
            f"class of {what} has {biggest} ({len(sizes)} classes): set task.n_splits={max(2, biggest)} or use "
            f"more shapes per class")
