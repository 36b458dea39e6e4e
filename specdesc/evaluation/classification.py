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
from .fitted import is_fold_features


#: libsvm's iteration cap per class pair (see the module docstring); a fit that reaches it is counted
MAX_ITER = 100_000


def make_classifier(*, scale: bool = True, C: float = 1.0, max_iter: int | None = None):
    """A linear SVM (libsvm, one-vs-one; at most ``max_iter`` iterations per class pair, default
    :data:`MAX_ITER`, -1: no cap), after per-feature standardization when ``scale``.

    Parameters
    ----------
    scale : bool, default True
        Put a :class:`~sklearn.preprocessing.StandardScaler` before the SVM (zero mean, unit variance
        per feature, learnt on the training rows).
    C : float, default 1.0
        The SVM's regularization parameter (larger: less regularization).
    max_iter : int, optional
        libsvm's iteration cap per class pair; default :data:`MAX_ITER`, -1 for none.

    Returns
    -------
    sklearn.pipeline.Pipeline or sklearn.svm.SVC
        The unfitted classifier: ``StandardScaler`` then ``SVC(kernel="linear")`` with ``scale``, else
        the ``SVC`` alone.

    See Also
    --------
    cross_validate : its repeated stratified cross-validated accuracy.

    References
    ----------
    .. [1] C. Cortes, V. Vapnik, "Support-vector networks", Machine Learning 20, 273-297 (1995).
    .. [2] C.-C. Chang, C.-J. Lin, "LIBSVM: A library for support vector machines", ACM Transactions on
       Intelligent Systems and Technology 2(3), 2011.

    Examples
    --------
    >>> [name for name, _ in make_classifier().steps]
    ['standardscaler', 'svc']
    >>> svm = make_classifier(scale=False, C=10.0)
    >>> type(svm).__name__, svm.kernel, svm.C, svm.max_iter
    ('SVC', 'linear', 10.0, 100000)
    """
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
    splits = list(splits)
    fold = is_fold_features(X)  # a fitted descriptor: fitted on each training fold alone
    if fold and hasattr(X, "prepare"):
        X.prepare([train for train, _ in splits])
    for train, test in splits:
        Xf = np.asarray(X(train), dtype=np.float64) if fold else X
        clf, cap = fit_classifier(Xf[train], y[train], scale=scale, C=C)
        X_test = Xf[test]
        capped += cap
        pred = clf.predict(X_test)
        accs.append(float(np.mean(pred == y[test])))
        cm += confusion_matrix(y[test], pred, labels=classes)
    return np.array(accs), cm, classes, capped


def cross_validate(X, y, *, n_splits: int = 10, n_repeats: int = 3, seed: int = 0, scale: bool = True,
                   C: float = 1.0) -> dict:
    """Repeated stratified k-fold accuracy of a linear SVM.

    The folds are scikit-learn's :class:`~sklearn.model_selection.RepeatedStratifiedKFold` of ``seed``;
    each training fold is fitted by :func:`make_classifier` (with ``scale`` and ``C``) and scored by
    its accuracy on the test fold. A class smaller than ``n_splits`` is allowed (its shapes spread over
    fewer folds) as long as some class fills every fold.

    Parameters
    ----------
    X : (n, d) array_like of float, or FoldFeatures
        The feature matrix, one row per shape; or a fitted descriptor's
        :class:`~specdesc.fitting.FoldFeatures`, whose matrix is made anew for each training
        fold by the descriptor fitted on that fold alone.
    y : (n,) array_like
        The class of each row.
    n_splits : int, default 10
        Folds per repeat.
    n_repeats : int, default 3
        Repeats of the k-fold split, each shuffled anew.
    seed : int, default 0
        The seed of the splits (the same seed gives the same folds for any features of the same ``y``).
    scale : bool, default True
        Standardize each feature on the training fold first.
    C : float, default 1.0
        The SVM's regularization parameter.

    Returns
    -------
    dict
        ``accuracy_mean``, ``accuracy_std`` (over all folds of all repeats, ``ddof=1``),
        ``fold_accuracies`` (n_repeats * n_splits, repeat-major), ``confusion`` (summed over all
        repeats, rows = true class), ``classes`` (as strings, in sorted order), ``n_splits``,
        ``n_repeats`` and ``n_capped`` (the fits that stopped at :data:`MAX_ITER`).

    Raises
    ------
    SpecdescError
        ``X`` is not 2-D or has not one row per label, ``y`` has fewer than two classes, or no class
        has ``n_splits`` rows.

    See Also
    --------
    classify : the same on a FeatureSet.
    paired_ttest : two feature matrices compared on the same folds.

    Examples
    --------
    Two well separated classes of six points in the plane:

    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> X = np.vstack([rng.normal(0.0, 1.0, (6, 2)), rng.normal(4.0, 1.0, (6, 2))])
    >>> y = ["a"] * 6 + ["b"] * 6
    >>> r = cross_validate(X, y, n_splits=3, n_repeats=2)
    >>> r["accuracy_mean"], len(r["fold_accuracies"]), r["confusion"], r["classes"]
    (1.0, 6, [[12, 0], [0, 12]], ['a', 'b'])
    """
    X = X if is_fold_features(X) else np.asarray(X, dtype=np.float64)
    y = np.asarray(y)
    _check(X, y, n_splits)
    cv = RepeatedStratifiedKFold(n_splits=n_splits, n_repeats=n_repeats, random_state=seed)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="The least populated class", category=UserWarning)
        accs, cm, classes, capped = _fold_accuracies(X, y, cv.split(np.zeros((len(y), 1)), y), scale, C)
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

    Both matrices are scored as by :func:`cross_validate` on the same folds, and the per-fold accuracy
    differences go to :func:`corrected_resampled_t` with ``n_test / n_train`` the mean test fold size
    over the rest of the shapes.

    Parameters
    ----------
    X1 : (n, d1) array_like of float, or FoldFeatures
        The first descriptor's features (a fitted descriptor's fitted on each training fold alone, as
        :func:`cross_validate` takes them).
    X2 : (n, d2) array_like of float, or FoldFeatures
        The second's, rows of the same shapes in the same order.
    y : (n,) array_like
        The class of each row.
    n_splits : int, default 10
        Folds per repeat.
    n_repeats : int, default 3
        Repeats of the k-fold split.
    seed : int, default 0
        The seed of the splits.
    scale : bool, default True
        Standardize each feature on the training fold first.
    C : float, default 1.0
        The SVM's regularization parameter, the same for both.

    Returns
    -------
    dict
        ``t``, ``p``, ``mean_difference`` (accuracy of ``X1`` minus that of ``X2``), both
        per-fold accuracy lists (``accuracies_a``, ``accuracies_b``, repeat-major), ``n_splits``,
        ``n_repeats``, ``n_capped`` (fits of either side that stopped at :data:`MAX_ITER`) and
        ``test`` (the test's name). A ``p`` of NaN means the per-fold differences do not vary (for
        instance, the two accuracy vectors are identical on every fold): the test is undefined.

    Raises
    ------
    SpecdescError
        ``X1``, ``X2`` and ``y`` differ in length, or the checks of :func:`cross_validate` fail on
        ``X1``.

    See Also
    --------
    compare : the same on two FeatureSets.
    holm : the adjustment of several such p-values.

    References
    ----------
    .. [1] C. Nadeau, Y. Bengio, "Inference for the generalization error", Machine Learning 52, 239-281
       (2003).

    Examples
    --------
    Informative features against noise, on the same three-fold splits repeated twice:

    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> X = np.vstack([rng.normal(0.0, 1.0, (6, 2)), rng.normal(4.0, 1.0, (6, 2))])
    >>> noise = rng.normal(0.0, 1.0, (12, 2))
    >>> tt = paired_ttest(X, noise, ["a"] * 6 + ["b"] * 6, n_splits=3, n_repeats=2)
    >>> tt["accuracies_a"], round(tt["mean_difference"], 4), round(tt["t"], 4), round(tt["p"], 4)
    ([1.0, 1.0, 1.0, 1.0, 1.0, 1.0], 0.4583, 2.9828, 0.0307)
    """
    X1, X2 = (X if is_fold_features(X) else np.asarray(X, float) for X in (X1, X2))
    y = np.asarray(y)
    if len(X1) != len(X2) or len(X1) != len(y):
        raise SpecdescError("paired t-test needs both descriptors on the same shapes")
    _check(X1, y, n_splits)
    _check(X2, y, n_splits)
    cv = RepeatedStratifiedKFold(n_splits=n_splits, n_repeats=n_repeats, random_state=seed)
    with warnings.catch_warnings():  # a class smaller than n_splits is fine: its shapes spread over fewer folds
        warnings.filterwarnings("ignore", message="The least populated class", category=UserWarning)
        splits = list(cv.split(np.zeros((len(y), 1)), y))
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
    NaN, NaN when the differences do not vary (equal on every fold).

    Parameters
    ----------
    d : (J,) array_like of float
        The differences of two methods' scores on the same ``J`` folds (all repeats).
    test_over_train : float
        ``n_test / n_train``, the ratio of a test fold's size to its training set's (``1 / (k - 1)``
        for k-fold cross-validation); 0 gives the plain paired t-test.

    Returns
    -------
    t : float
        The statistic (``var`` with ``ddof=1``); NaN when the differences do not vary (``J < 2``, or
        equal on every fold: a variance within rounding error of the differences' size counts as none,
        so that equal non-zero differences such as ``0.1`` on every fold give NaN, not ``t ~ 6e15``).
    p : float
        Its two-sided p-value under Student's t with ``J - 1`` degrees of freedom; NaN with ``t``.

    See Also
    --------
    paired_ttest : the folds and differences of two feature matrices.

    References
    ----------
    .. [1] C. Nadeau, Y. Bengio, "Inference for the generalization error", Machine Learning 52, 239-281
       (2003).

    Examples
    --------
    >>> t, p = corrected_resampled_t([0.1, 0.0, 0.05, 0.1, 0.0], 0.5)
    >>> round(t, 4), round(p, 4)
    (1.1952, 0.298)
    >>> corrected_resampled_t([0.0, 0.0, 0.0], 0.5)  # identical accuracies on every fold: undefined
    (nan, nan)
    >>> corrected_resampled_t([0.1, 0.1, 0.1], 0.5)  # a constant lead: no variance to test against
    (nan, nan)
    """
    d = np.asarray(d, dtype=np.float64)
    J = len(d)
    var = float(np.var(d, ddof=1)) if J > 1 else 0.0
    # equal differences on every fold (0.1 each) leave a rounding-error variance (1e-34), which would give
    # t ~ 6e15: a variance within rounding of the differences' own size is no variance
    if not var > (64.0 * np.finfo(np.float64).eps * float(np.abs(d).max(initial=0.0))) ** 2:
        return float("nan"), float("nan")
    t = float(np.mean(d) / np.sqrt((1.0 / J + test_over_train) * var))
    return t, float(2 * stats.t.sf(abs(t), J - 1))


def holm(pvalues) -> list[float]:
    """Holm's step-down adjusted p-values, in the order given (NaN stays NaN and is not counted):
    the i-th smallest of m is multiplied by ``m - i + 1``, made monotone, capped at 1.

    Rejecting every hypothesis whose adjusted p-value is at most ``alpha`` controls the family-wise
    error rate at ``alpha``.

    Parameters
    ----------
    pvalues : (m,) array_like of float
        The raw p-values of the comparisons of one family (NaN: an undefined test).

    Returns
    -------
    list of float
        The adjusted p-values, one per input, in its order.

    See Also
    --------
    paired_ttest : where the p-values come from.

    References
    ----------
    .. [1] S. Holm, "A simple sequentially rejective multiple test procedure", Scandinavian Journal of
       Statistics 6(2), 65-70 (1979).

    Examples
    --------
    >>> holm([0.01, 0.04, 0.03, float("nan")])  # 3 * 0.01; 2 * 0.03; 1 * 0.04, raised to 0.06
    [0.03, 0.06, 0.06, nan]
    """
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
    if is_fold_features(X):
        if len(X) != len(y):
            raise SpecdescError(f"fold features of {len(X)} shapes and labels ({len(y)},) do not match")
    elif X.ndim != 2 or len(X) != len(y):
        raise SpecdescError(f"features {X.shape} and labels ({len(y)},) do not match")
    _, counts = np.unique(y, return_counts=True)
    if len(counts) < 2:
        raise SpecdescError("classification needs at least two classes")
    if counts.max() < n_splits:
        raise SpecdescError(f"{n_splits}-fold cross-validation needs a class with at least {n_splits} shapes")


def classify(fs, *, n_splits: int = 10, n_repeats: int = 3, seed: int = 0, scale: bool = True, C: float = 1.0) -> dict:
    """:func:`cross_validate` of a :class:`~specdesc.features.FeatureSet` (its rows and labels).

    Parameters
    ----------
    fs : FeatureSet or FoldFeatures
        One descriptor's features over a dataset (:func:`specdesc.pipeline.compute_features`), or a fitted
        descriptor's, fitted on each training fold alone.
    n_splits : int, default 10
        Folds per repeat.
    n_repeats : int, default 3
        Repeats of the k-fold split.
    seed : int, default 0
        The seed of the splits.
    scale : bool, default True
        Standardize each feature on the training fold first.
    C : float, default 1.0
        The SVM's regularization parameter.

    Returns
    -------
    dict
        What :func:`cross_validate` returns: ``accuracy_mean``, ``accuracy_std``, ``fold_accuracies``,
        ``confusion``, ``classes``, ``n_splits``, ``n_repeats``, ``n_capped``.

    Raises
    ------
    SpecdescError
        As :func:`cross_validate`: fewer than two classes, or no class with ``n_splits`` shapes.

    See Also
    --------
    compare : two FeatureSets on the same folds.

    Examples
    --------
    >>> import numpy as np
    >>> from specdesc.features import FeatureSet
    >>> rng = np.random.default_rng(0)
    >>> X = np.vstack([rng.normal(0.0, 1.0, (6, 2)), rng.normal(4.0, 1.0, (6, 2))])
    >>> fs = FeatureSet("toy", {}, X, np.array([f"s{i}" for i in range(12)]), np.array(["a"] * 6 + ["b"] * 6))
    >>> r = classify(fs, n_splits=3, n_repeats=1)
    >>> r["accuracy_mean"], r["fold_accuracies"], r["n_capped"]
    (1.0, [1.0, 1.0, 1.0], 0)
    """
    X = fs if is_fold_features(fs) else fs.X
    return cross_validate(X, fs.labels, n_splits=n_splits, n_repeats=n_repeats, seed=seed, scale=scale, C=C)


def compare(a, b, *, n_splits: int = 10, n_repeats: int = 3, seed: int = 0, scale: bool = True, C: float = 1.0) -> dict:
    """:func:`paired_ttest` of FeatureSet ``a`` against ``b`` on the shapes both hold, in one order
    (``against``: ``b``'s descriptor; ``n_shapes``: how many).

    The shapes are matched by name (:func:`specdesc.features.align`), in ``a``'s order, so a shape that
    failed for one descriptor is left out of both.

    Parameters
    ----------
    a : FeatureSet or FoldFeatures
        The first descriptor's features (the labels are taken from it); a fitted descriptor's
        :class:`~specdesc.fitting.FoldFeatures` are fitted on each training fold alone.
    b : FeatureSet or FoldFeatures
        The second's, over the same dataset.
    n_splits : int, default 10
        Folds per repeat.
    n_repeats : int, default 3
        Repeats of the k-fold split.
    seed : int, default 0
        The seed of the splits.
    scale : bool, default True
        Standardize each feature on the training fold first.
    C : float, default 1.0
        The SVM's regularization parameter.

    Returns
    -------
    dict
        ``against``, ``n_shapes`` and the entries of :func:`paired_ttest` (``t``, ``p``,
        ``mean_difference``: ``a``'s accuracy minus ``b``'s, the per-fold accuracies, ...).

    Raises
    ------
    SpecdescError
        As :func:`paired_ttest`, on the shared shapes.

    See Also
    --------
    classify : one FeatureSet's accuracy.
    holm : the adjustment of several comparisons.

    References
    ----------
    .. [1] C. Nadeau, Y. Bengio, "Inference for the generalization error", Machine Learning 52, 239-281
       (2003).

    Examples
    --------
    ``b`` holds the same shapes in the reverse order; they are aligned before the test:

    >>> import numpy as np
    >>> from specdesc.features import FeatureSet
    >>> rng = np.random.default_rng(0)
    >>> X = np.vstack([rng.normal(0.0, 1.0, (6, 2)), rng.normal(4.0, 1.0, (6, 2))])
    >>> names, labels = np.array([f"s{i}" for i in range(12)]), np.array(["a"] * 6 + ["b"] * 6)
    >>> a = FeatureSet("good", {}, X, names, labels)
    >>> b = FeatureSet("noise", {}, rng.normal(0.0, 1.0, (12, 2)), names[::-1], labels[::-1])
    >>> r = compare(a, b, n_splits=3, n_repeats=1)
    >>> r["against"], r["n_shapes"], r["accuracies_a"], round(r["mean_difference"], 4)
    ('noise', 12, [1.0, 1.0, 1.0], 0.25)
    """
    from ..features import align

    if is_fold_features(a) or is_fold_features(b):  # a fitted descriptor: compared on the shapes both hold
        common = [n for n in a.names if n in set(map(str, b.names))]
        a, b = (x.restricted(common) if is_fold_features(x) else x.subset(common) for x in (a, b))
    else:
        a, b = align(a, b)
    tt = paired_ttest(*(x if is_fold_features(x) else x.X for x in (a, b)), a.labels, n_splits=n_splits,
                      n_repeats=n_repeats, seed=seed, scale=scale, C=C)
    against = b.descriptor if isinstance(b.descriptor, str) else (b.descriptor.name or type(b.descriptor).__name__)
    return {"against": against, "n_shapes": len(a.names), **tt}


def check_folds(labels, n_splits: int, what: str = "the dataset") -> None:
    """Refuse, before anything is computed, a fold count the classes of ``labels`` cannot fill.

    The rule is :func:`cross_validate`'s: at least two classes, and one of at least ``n_splits`` shapes.

    Parameters
    ----------
    labels : iterable
        The class of every shape.
    n_splits : int
        The number of folds asked for.
    what : str, default "the dataset"
        What the labels are of, for the message.

    Raises
    ------
    SpecdescError
        The labels have fewer than two classes, or none with ``n_splits`` shapes; the message names
        the largest class's size and a fold count that would do.

    See Also
    --------
    cross_validate : the cross-validation these folds are for.

    Examples
    --------
    >>> labels = ["a"] * 6 + ["b"] * 4
    >>> check_folds(labels, 5)  # fine: nothing returned
    >>> try:
    ...     check_folds(labels, 10, "toy")
    ... except SpecdescError as e:
    ...     print(e)
    10-fold cross-validation needs two classes and one with at least 10 shapes; the largest class of toy has 6
    (2 classes): set task.n_splits=6 or use more shapes per class
    """
    from collections import Counter

    sizes = Counter(labels)
    if len(sizes) < 2 or max(sizes.values()) < n_splits:
        biggest = max(sizes.values()) if sizes else 0
        raise SpecdescError(
            f"{n_splits}-fold cross-validation needs two classes and one with at least {n_splits} shapes; the largest "
            f"class of {what} has {biggest} ({len(sizes)} classes): set task.n_splits={max(2, biggest)} or use "
            f"more shapes per class")
