import numpy as np
import pytest

from specdesc import SpecdescError
from specdesc.evaluation import cross_validate, paired_ttest


def blobs(sep, n=20, d=5, k=3, seed=0):
    rng = np.random.default_rng(seed)
    centers = rng.normal(size=(k, d)) * sep
    y = np.repeat(np.arange(k), n)
    return centers[y] + rng.normal(size=(len(y), d)), y


def test_separable_classes_are_classified_perfectly():
    X, y = blobs(sep=50)
    r = cross_validate(X, y)
    assert r["accuracy_mean"] == 1.0 and len(r["fold_accuracies"]) == 30
    cm = np.array(r["confusion"])
    assert cm.trace() == cm.sum() == 3 * len(y)  # every shape predicted once per repeat


def test_random_labels_are_near_chance():
    X, _ = blobs(sep=0.0, n=30, k=3)
    y = np.random.default_rng(1).permutation(np.repeat(np.arange(3), 30))
    r = cross_validate(X, y, n_repeats=2)
    assert 0.15 < r["accuracy_mean"] < 0.55


def test_repeatable_and_seeded():
    X, y = blobs(sep=1.0)
    a, b = cross_validate(X, y, seed=3), cross_validate(X, y, seed=3)
    assert a["fold_accuracies"] == b["fold_accuracies"]


def test_paired_ttest_uses_the_same_folds():
    X, y = blobs(sep=1.5, n=20)
    same = paired_ttest(X, X.copy(), y)
    assert same["accuracies_a"] == same["accuracies_b"] and np.isnan(same["p"])
    noise = np.random.default_rng(5).normal(size=X.shape) * 5
    r = paired_ttest(X, X + noise, y)
    assert len(r["accuracies_a"]) == 10 and r["p"] < 0.05 and r["t"] > 0
    from scipy import stats

    assert r["p"] == pytest.approx(stats.ttest_rel(r["accuracies_a"], r["accuracies_b"]).pvalue)


def test_errors():
    X, y = blobs(sep=1.0, n=4)
    with pytest.raises(SpecdescError, match="at least 10"):
        cross_validate(X, y)
    with pytest.raises(SpecdescError, match="two classes"):
        cross_validate(X, np.zeros(len(X)))
