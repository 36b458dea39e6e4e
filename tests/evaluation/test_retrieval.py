import numpy as np
import pytest

from specdesc import SpecdescError
from specdesc.evaluation import pairwise_distances, retrieval_metrics


def test_hand_computed_example():
    """labels [0,0,0,1,1,1,1] at 1-D positions [0, .1, .5, .3, .35, .9, 1.0] (worked out by hand)."""
    x = np.array([0, 0.1, 0.5, 0.3, 0.35, 0.9, 1.0])[:, None]
    m = retrieval_metrics(pairwise_distances(x), [0, 0, 0, 1, 1, 1, 1])
    assert m["NN"] == pytest.approx(0.8571, abs=5e-5)
    assert m["FT"] == pytest.approx(0.4286, abs=5e-5)
    assert m["ST"] == pytest.approx(0.9286, abs=5e-5)
    assert m["E"] == pytest.approx(0.5952, abs=5e-5)
    assert m["DCG"] == pytest.approx(0.7189, abs=5e-5)


def test_one_query_by_hand():
    """[a a b a b] at positions 0..4, every query worked out by hand (ties broken by index).

    Query 0 ranks 1 2 3 4, relevance 1 0 1 0 (r = 2): NN 1, FT 1/2, ST 2/2, E over 4 results
    (P = 2/4, R = 1) 2/3, DCG (1 + 1/log2 3) / (1 + 1/log2 2); and so on for the others."""
    x = np.array([0.0, 1.0, 2.0, 3.0, 4.0])[:, None]
    D = pairwise_distances(x)
    labels = np.array(["a", "a", "b", "a", "b"])
    sub = retrieval_metrics(D, labels)
    q0 = {"NN": 1.0, "FT": 0.5, "ST": 1.0, "E": 2 / 3, "DCG": (1 + 1 / np.log2(3)) / 2.0, "mAP": (1 + 2 / 3) / 2}
    per = {
        0: q0,
        1: {"NN": 1.0, "FT": 0.5, "ST": 1.0, "E": 2 / 3, "DCG": (1 + 1 / np.log2(3)) / 2.0,  # 0 and 2 tie: 0 first
            "mAP": (1 + 2 / 3) / 2},
        2: {"NN": 0.0, "FT": 0.0, "ST": 0.0, "E": 2 * (1 / 4) * 1 / (1 / 4 + 1), "DCG": (1 / np.log2(4)) / 1.0,
            "mAP": 1 / 4},
        3: {"NN": 0.0, "FT": 0.0, "ST": 1.0, "E": 2 / 3, "DCG": (1 / np.log2(3) + 1 / np.log2(4)) / 2.0,
            "mAP": (1 / 3 + 2 / 4) / 2},
        4: {"NN": 0.0, "FT": 0.0, "ST": 1.0, "E": 2 * (1 / 4) * 1 / (1 / 4 + 1), "DCG": 1.0, "mAP": 1 / 2},
    }
    for k in ("NN", "FT", "ST", "E", "DCG", "mAP"):
        assert sub[k] == pytest.approx(np.mean([per[q][k] for q in per]), rel=1e-12), k
    # precision-recall, interpolated: query 2's one relevant result at rank 4 gives 1/4 at every recall
    assert sub["pr"][0] == pytest.approx(np.mean([1.0, 1.0, 1 / 4, 1 / 2, 1 / 2]))  # recall 0.1: the first hit
    assert sub["per_class"]["a"]["n"] == 3 and sub["per_class"]["b"]["NN"] == 0.0


def test_perfect_separation_scores_one():
    x = np.concatenate([np.zeros(4), 10 + np.arange(4) * 0.01])[:, None]
    m = retrieval_metrics(pairwise_distances(x), [0] * 4 + [1] * 4)
    for k in ("NN", "FT", "ST", "DCG"):
        assert m[k] == pytest.approx(1.0)


def test_singletons_are_left_out():
    x = np.array([0.0, 0.1, 5.0])[:, None]
    m = retrieval_metrics(pairwise_distances(x), ["a", "a", "b"])
    assert m["n_queries"] == 2 and m["NN"] == 1.0
    with pytest.raises(SpecdescError, match="single shape"):
        retrieval_metrics(pairwise_distances(x), ["a", "b", "c"])


def test_distances():
    X = np.array([[0.0, 0.0], [3.0, 4.0]])
    assert pairwise_distances(X)[0, 1] == 5.0
    assert pairwise_distances(X, "l1")[0, 1] == 7.0
    assert pairwise_distances(np.array([[1.0, 0.0], [0.0, 2.0]]), "cosine")[0, 1] == pytest.approx(1.0)
    with pytest.raises(SpecdescError, match="unknown distance"):
        pairwise_distances(X, "hamming")


def test_cross_retrieval_by_hand():
    """Database [a a b] at 0, 1, 2; queries a at 0.1 (own: row 0) and b at 1.2 (own: row 2).

    Query a ranks rows 0 1 2, relevance 1 1 0 (r = 2): NN 1, FT 1, ST 1, E over 3 results
    (P = 2/3, R = 1) 0.8, DCG 1, its own first. Query b ranks 1 2 0, relevance 0 1 0 (r = 1):
    NN 0, FT 0, ST 1, E (P = 1/3, R = 1) 0.5, DCG 1 / 1 = 1 (1/log2 2 = 1), its own second."""
    from specdesc.evaluation import cross_retrieval_metrics

    D = pairwise_distances(np.array([[0.1], [1.2]]), Y=np.array([[0.0], [1.0], [2.0]]))
    m = cross_retrieval_metrics(D, ["a", "b"], ["a", "a", "b"], own=np.array([0, 2]))
    want = {"NN": 0.5, "FT": 0.5, "ST": 1.0, "E": 0.65, "DCG": 1.0, "self_match": 0.5, "n_queries": 2,
            "mAP": (1.0 + 0.5) / 2}  # AP: a (1 + 1) / 2; b precision 1/2 at its one relevant result
    assert {k: m[k] for k in want} == pytest.approx(want, rel=1e-12)
    assert m["pr"] == pytest.approx([0.75] * 10)  # a: precision 1 at every recall; b: 1/2
    assert m["per_class"] == {"a": {"NN": 1.0, "FT": 1.0, "n": 1}, "b": {"NN": 0.0, "FT": 0.0, "n": 1}}
    with pytest.raises(SpecdescError, match="queries have 2 features, the database 1"):
        pairwise_distances(np.zeros((2, 2)), Y=np.zeros((3, 1)))


def test_chi2_and_wesd_by_hand():
    """chi2 of [1, 0, 3] and [0, 0, 1]: (1/1 + 0 + 4/4) / 2 = 1. WESD of (1, 2) and (2, 4):
    |1/2 - 1| = 1/2 and |1/4 - 1/2| = 1/4, rho_2 = sqrt(1/4 + 1/16) = sqrt(5)/4; normalized by
    sqrt(1^2 + (1/2)^2) = sqrt(5)/2: 1/2."""
    h = np.array([[1.0, 0.0, 3.0], [0.0, 0.0, 1.0]])
    assert pairwise_distances(h, "chi2")[0, 1] == pytest.approx(1.0)
    ev = np.array([[1.0, 2.0], [2.0, 4.0]])
    assert pairwise_distances(ev, "wesd")[0, 1] == pytest.approx(np.sqrt(5) / 4)
    assert pairwise_distances(ev, "nwesd")[1, 0] == pytest.approx(0.5)
    assert pairwise_distances(ev, "wesd")[0, 0] == 0.0
    with pytest.raises(SpecdescError, match="wesd is a distance between spectra: it needs positive eigenvalues"):
        pairwise_distances(np.array([[0.0, 1.0], [1.0, 2.0]]), "wesd")
    with pytest.raises(SpecdescError, match="chi2 distance is for non-negative histograms"):
        pairwise_distances(-h, "chi2")


def test_a_single_class_is_warned_about(caplog):
    """Issue 22, finding 18: one class scored perfect retrieval without a word."""
    X = np.arange(8, dtype=float)[:, None]
    with caplog.at_level("WARNING"):
        m = retrieval_metrics(np.abs(X - X.T), ["a"] * 8)
    assert m["NN"] == 1.0 and m["n_classes"] == 1
    assert "one class" in caplog.text and "by construction" in m["warnings"][0]
    assert "warnings" not in retrieval_metrics(np.abs(X - X.T), list("aaaabbbb"))


def test_bootstrap_intervals_over_queries():
    from specdesc.evaluation.retrieval import bootstrap_ci

    assert bootstrap_ci([0.5] * 10) == [0.5, 0.5]
    lo, hi = bootstrap_ci([0.0] * 50 + [1.0] * 50)
    # the mean of 100 Bernoulli(1/2): standard error 0.05, so about 0.5 -+ 0.098
    assert 0.38 < lo < 0.43 and 0.57 < hi < 0.62
    X = np.random.default_rng(0).normal(size=(20, 3))
    m = retrieval_metrics(np.linalg.norm(X[:, None] - X[None], axis=2), list("ab") * 10)
    for k in ("NN", "FT", "mAP"):
        assert m["ci"][k][0] <= m[k] <= m["ci"][k][1]
