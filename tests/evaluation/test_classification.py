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
    assert len(r["accuracies_a"]) == 30 and r["p"] < 0.05 and r["t"] > 0  # 3 x 10 folds, the same for both
    assert r["accuracies_a"] == cross_validate(X, y)["fold_accuracies"]  # the folds cross_validate reports
    from specdesc.evaluation import corrected_resampled_t

    d = np.subtract(r["accuracies_a"], r["accuracies_b"])
    assert (r["t"], r["p"]) == pytest.approx(corrected_resampled_t(d, 6 / 54))  # 60 shapes: 6 test, 54 train


def test_errors():
    X, y = blobs(sep=1.0, n=4)
    with pytest.raises(SpecdescError, match="at least 10"):
        cross_validate(X, y)
    with pytest.raises(SpecdescError, match="two classes"):
        cross_validate(X, np.zeros(len(X)))


def test_the_corrected_resampled_t_test_by_hand():
    """Nadeau and Bengio: t = mean(d) / sqrt((1/J + n_test/n_train) var(d)), J - 1 degrees of freedom."""
    from scipy import stats

    from specdesc.evaluation import corrected_resampled_t

    d = np.array([0.0, 0.1, 0.0, 0.1, 0.05, 0.0, 0.1, 0.0, 0.05, 0.1])  # mean 0.05, var (ddof 1) 0.0020
    t, p = corrected_resampled_t(d, 1 / 9)
    assert t == pytest.approx(0.05 / np.sqrt((0.1 + 1 / 9) * np.var(d, ddof=1)))
    assert p == pytest.approx(2 * stats.t.sf(t, 9))
    t_plain = stats.ttest_1samp(d, 0).statistic  # the uncorrected paired test: larger t, smaller p
    assert t < t_plain and p > stats.ttest_1samp(d, 0).pvalue
    assert np.isnan(corrected_resampled_t(np.zeros(10), 1 / 9)[1])  # identical on every fold: undefined
    # a constant non-zero lead: np.var leaves ~1e-34 of rounding, which gave t ~ 6e15 and p ~ 2e-32
    assert np.var(np.full(3, 0.1), ddof=1) > 0
    assert all(np.isnan(corrected_resampled_t(np.full(3, 0.1), 0.5)))
    assert np.isfinite(corrected_resampled_t([0.1, 0.1, 0.1 + 1e-9], 0.5)[0])  # a real (tiny) variance is one


def test_perfect_against_near_perfect_is_no_longer_p_0_001():
    """The trial's finding: every descriptor at 100% got p = 0.00121 against the reference."""
    X, y = blobs(sep=6.0, n=20)
    noisy = X + np.random.default_rng(1).normal(size=X.shape) * 6.0
    r = paired_ttest(X, noisy, y, n_splits=5, n_repeats=3)
    assert len(r["accuracies_a"]) == 15 and r["test"].startswith("corrected resampled")
    assert np.mean(r["accuracies_a"]) > np.mean(r["accuracies_b"])
    from scipy import stats

    plain = stats.ttest_rel(r["accuracies_a"], r["accuracies_b"]).pvalue
    assert r["p"] > plain  # the correction widens the variance


def test_holm_by_hand():
    from specdesc.evaluation import holm

    # sorted 0.01, 0.02, 0.04 of m = 3: 0.03, 0.04, 0.04 (monotone); NaN is not counted
    assert holm([0.04, 0.01, float("nan"), 0.02]) == pytest.approx([0.04, 0.03, float("nan"), 0.04], nan_ok=True)
    assert holm([0.9, 0.8]) == [1.0, 1.0]


def test_fits_stopped_at_the_iteration_cap_are_counted(monkeypatch):
    """libsvm's iterations are capped (it can cycle forever on a degenerate class pair); every fit
    that stops at the cap is counted in the result, none when the cap is far away."""
    from specdesc.evaluation import classification as cl
    from specdesc.evaluation.tuning import nested_cv

    X, y = blobs(sep=0.3, n=20, k=3)  # overlapping classes: libsvm needs more than a few iterations
    r = cross_validate(X, y, n_repeats=1)
    assert r["n_capped"] == 0
    monkeypatch.setattr(cl, "MAX_ITER", 2)
    r = cross_validate(X, y, n_repeats=1)
    assert r["n_capped"] == 10  # every fold's fit stopped early
    t = paired_ttest(X, X[:, ::-1], y, n_repeats=1)
    assert t["n_capped"] == 20
    cv = nested_cv([X, X[:, :2]], y, Cs=[1.0, 10.0], n_splits=5, n_repeats=1, inner_splits=2)
    assert cv["n_fits"] == 5 * (2 * 2 * 2 + 1) == cv["n_capped"]
