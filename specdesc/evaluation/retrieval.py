"""Shape-retrieval metrics as the Princeton Shape Benchmark computes them.

For every query: the query itself is excluded, the other shapes are ranked by distance (ties by
index), and with ``r = class size - 1``:

* NN: 1 if the first result is of the query's class;
* FT (first tier): relevant results among the top ``r``, over ``r``;
* ST (second tier): relevant results among the top ``2r``, over ``r``;
* E (e-measure): the F-measure of the first ``min(32, n - 1)`` results, ``P = hits / that count``,
  ``R = hits / r``, ``E = 2PR / (P + R)``;
* DCG: ``G_1 + sum_{i>=2} G_i / log2(i)`` with ``G_i = 1`` for a relevant i-th result, over the
  same sum for an ideal ranking;
* mAP: the mean over queries of the average precision, ``(1/r) sum_k P@k`` over the ranks ``k`` of
  the ``r`` relevant results;
* the precision-recall curve as the Princeton Shape Benchmark draws it: at each recall level
  ``0.1, 0.2, ..., 1`` (:data:`RECALL_LEVELS`), a query's precision is the best precision at that
  recall or beyond (interpolated), and the curve is its mean over the queries.

Each is averaged over all queries. Shapes alone in their class (``r = 0``) have nothing to
retrieve; they are left out of the averages, and the count is reported. A dataset of one class
scores 1 everywhere by construction: that is warned about and recorded (``warnings``).

Each average comes with a bootstrap confidence interval over the queries (``ci``: the 2.5% and
97.5% quantiles of the mean over :data:`BOOTSTRAP` resamples of the queries, seeded), which says
how far a difference between two descriptors on one dataset can be read.

:func:`cross_retrieval_metrics` scores queries against a separate database (point clouds against
meshes, transformed shapes against clean ones): nothing is excluded, ``r`` is the number of
database shapes of the query's class, and the self-match rate says how often the nearest database
shape is the query's own.
"""

from __future__ import annotations

import logging

import numpy as np

from ..errors import SpecdescError
from .distances import pairwise_distances

log = logging.getLogger(__name__)

#: bootstrap resamples of the queries for the confidence intervals
BOOTSTRAP = 1000

METRIC_NAMES = ("NN", "FT", "ST", "E", "DCG")
#: the recall levels of the precision-recall curve
RECALL_LEVELS = tuple(np.round(np.arange(1, 11) / 10, 1))


def retrieval_metrics(D: np.ndarray, labels, *, e_count: int = 32, ci: bool = True) -> dict[str, float]:
    """NN, FT, ST, E, DCG and mAP of a distance matrix ``D`` (n, n) and class ``labels`` (n,).

    Every shape is a query against the others, with the definitions of the module's docstring (the
    Princeton Shape Benchmark's).

    Parameters
    ----------
    D : (n, n) array_like of float
        Distances, finite; the diagonal is not read (the query is excluded).
    labels : (n,) array_like
        The class of each shape.
    e_count : int, default 32
        How many results the E-measure reads (``min(e_count, n - 1)``).
    ci : bool, default True
        Whether to add bootstrap confidence intervals over the queries (``ci``); a caller that scores
        hundreds of settings and reports none of them leaves them out.

    Returns
    -------
    dict
        ``NN``, ``FT``, ``ST``, ``E``, ``DCG``, ``mAP`` (floats in [0, 1]), ``n_queries`` (the
        queries averaged over: shapes alone in their class have nothing to retrieve), ``n_classes``,
        ``pr`` (the mean interpolated precision at :data:`RECALL_LEVELS`), ``per_class`` (class -> NN,
        FT and the number of queries), ``ci`` with ``ci=True``, and ``warnings`` when every shape is
        of one class.

    Raises
    ------
    SpecdescError
        ``D`` is not (n, n) for n labels, has non-finite entries, or n < 2.

    See Also
    --------
    retrieve : the same from a FeatureSet and a distance name.
    cross_retrieval_metrics : queries against a separate database.

    References
    ----------
    .. [1] P. Shilane, P. Min, M. Kazhdan, T. Funkhouser, "The Princeton Shape Benchmark", Shape
       Modeling International, 2004 (NN, first and second tier, E-measure, DCG).
    .. [2] K. Jarvelin, J. Kekalainen, "Cumulated gain-based evaluation of IR techniques", ACM TOIS
       20(4), 2002 (DCG).
    .. [3] C. J. van Rijsbergen, *Information Retrieval*, 2nd ed., 1979 (the E- and F-measures).

    Examples
    --------
    Four shapes on a line, classes a b a b: each query's nearest shape is of the other class (NN 0),
    and its classmate comes second or third, so the average precisions are 1/2, 1/3, 1/3, 1/2:

    >>> import numpy as np
    >>> x = np.array([0.0, 1.0, 2.0, 3.0])
    >>> m = retrieval_metrics(np.abs(x[:, None] - x[None, :]), ["a", "b", "a", "b"], ci=False)
    >>> float(m["NN"]), round(float(m["mAP"]), 4), m["n_queries"]
    (0.0, 0.4167, 4)
    """
    D = np.asarray(D, dtype=np.float64)
    labels = np.asarray(labels)
    n = len(labels)
    if D.shape != (n, n):
        raise SpecdescError(f"distance matrix has shape {D.shape}, expected ({n}, {n}) for {n} labels")
    if n < 2:
        raise SpecdescError("retrieval needs at least two shapes")
    if not np.isfinite(D).all():
        raise SpecdescError("distance matrix has non-finite entries")
    _, lab = np.unique(labels, return_inverse=True)
    sizes = np.bincount(lab)
    warn = []
    if len(sizes) == 1:
        warn.append(f"all {n} shapes are of one class ({labels[0]!r}): every result is relevant, so every score is 1 "
                    f"by construction and says nothing of the descriptor")
        log.warning("%s", warn[-1])
    per = _empty()
    m_e = min(e_count, n - 1)
    for q in range(n):
        r = int(sizes[lab[q]] - 1)
        if r == 0:
            continue
        others = np.delete(np.arange(n), q)
        order = others[np.argsort(D[q, others], kind="stable")]
        _score((lab[order] == lab[q]).astype(np.float64), r, m_e, per)
        per["_class"].append(labels[q])
    out = _averages(per, ci=ci)
    out["n_classes"] = int(len(sizes))
    if warn:
        out["warnings"] = warn
    return out


def cross_retrieval_metrics(D: np.ndarray, query_labels, db_labels, *, own=None,
                            e_count: int = 32) -> dict[str, float]:
    """NN, FT, ST, E and DCG of queries against a separate database.

    The definitions are those of :func:`retrieval_metrics` (the module's docstring), except that
    nothing is excluded: every database shape is ranked (the query's own counts as relevant), ``r`` is
    the number of database shapes of the query's class, and the E-measure reads the first
    ``min(e_count, n_db)`` results. Queries of a class the database lacks are left out.

    Parameters
    ----------
    D : (n_queries, n_db) array_like of float
        Distances from each query to each database shape, finite.
    query_labels : (n_queries,) array_like
        The class of each query.
    db_labels : (n_db,) array_like
        The class of each database shape.
    own : (n_queries,) sequence of int, optional
        The database row of each query's own shape (-1: none); adds ``self_match``, the fraction
        of queries whose nearest database shape is their own.
    e_count : int, default 32
        How many results the E-measure reads (at most ``n_db``).

    Returns
    -------
    dict
        ``NN``, ``FT``, ``ST``, ``E``, ``DCG``, ``mAP`` (floats in [0, 1], averaged over the queries
        kept), ``n_queries`` (how many were kept), ``ci`` (bootstrap intervals, :func:`bootstrap_ci`),
        ``pr`` (the mean interpolated precision at :data:`RECALL_LEVELS`), ``per_class`` (class -> NN,
        FT and the number of queries) and, with ``own``, ``self_match`` (over the kept queries with an
        own shape; NaN when there is none).

    Raises
    ------
    SpecdescError
        ``D`` is not (n_queries, n_db) for the labels, has non-finite entries, there is no query or no
        database shape, or no query's class is in the database.

    See Also
    --------
    retrieval_metrics : every shape a query against the others.
    retrieve_across : the same from two FeatureSets.

    References
    ----------
    .. [1] P. Shilane, P. Min, M. Kazhdan, T. Funkhouser, "The Princeton Shape Benchmark", Shape
       Modeling International, 2004.

    Examples
    --------
    Three queries on a line against four database shapes; the third query's class ``c`` is not in the
    database, so it is left out:

    >>> import numpy as np
    >>> db, q = np.array([0.0, 1.0, 10.0, 11.0]), np.array([0.4, 10.3, 5.0])
    >>> D = np.abs(q[:, None] - db[None, :])
    >>> m = cross_retrieval_metrics(D, ["a", "b", "c"], ["a", "a", "b", "b"], own=[0, 3, -1])
    >>> m["n_queries"], m["NN"], m["mAP"]
    (2, 1.0, 1.0)
    >>> m["self_match"]  # the second query's nearest shape (at 10) is not its own (at 11)
    0.5
    """
    D = np.asarray(D, dtype=np.float64)
    ql, dl = np.asarray(query_labels), np.asarray(db_labels)
    if D.shape != (len(ql), len(dl)):
        raise SpecdescError(f"distance matrix has shape {D.shape}, expected ({len(ql)}, {len(dl)})")
    if len(dl) < 1 or len(ql) < 1:
        raise SpecdescError("cross retrieval needs at least one query and one database shape")
    if not np.isfinite(D).all():
        raise SpecdescError("distance matrix has non-finite entries")
    per = _empty()
    m_e = min(e_count, len(dl))
    nearest_own = []
    for q in range(len(ql)):
        rel_all = (dl == ql[q]).astype(np.float64)
        r = int(rel_all.sum())
        if r == 0:
            continue
        order = np.argsort(D[q], kind="stable")
        _score(rel_all[order], r, m_e, per)
        per["_class"].append(ql[q])
        if own is not None and own[q] >= 0:
            nearest_own.append(float(order[0] == own[q]))
    out = _averages(per)
    if own is not None:
        out["self_match"] = float(np.mean(nearest_own)) if nearest_own else float("nan")
    return out


def _empty() -> dict:
    return {k: [] for k in (*METRIC_NAMES, "mAP", "pr", "_class")}


def _score(rel: np.ndarray, r: int, m_e: int, per: dict) -> None:
    """One query's metrics from its ranked relevance vector ``rel`` and ``r`` relevant shapes."""
    per["NN"].append(rel[0])
    per["FT"].append(rel[:r].sum() / r)
    per["ST"].append(rel[: 2 * r].sum() / r)
    hits = rel[:m_e].sum()
    p, rc = hits / m_e, hits / r
    per["E"].append(0.0 if hits == 0 else 2 * p * rc / (p + rc))
    disc = np.ones(len(rel))
    disc[1:] = 1.0 / np.log2(np.arange(2, len(rel) + 1))
    per["DCG"].append(float((rel * disc).sum() / disc[:r].sum()))
    hits = np.cumsum(rel)
    precision = hits / np.arange(1, len(rel) + 1)
    per["mAP"].append(float((precision * rel).sum() / r))
    recall = hits / r
    best = np.maximum.accumulate(precision[::-1])[::-1]  # the best precision at this rank or later
    at = np.searchsorted(recall, np.asarray(RECALL_LEVELS) - 1e-12)  # the first rank reaching each level
    per["pr"].append(best[np.minimum(at, len(rel) - 1)])


def _averages(per: dict, ci: bool = True) -> dict:
    if not per["NN"]:
        raise SpecdescError("every class has a single shape: nothing to retrieve")
    out = {k: float(np.mean(per[k])) for k in (*METRIC_NAMES, "mAP")}
    out["n_queries"] = len(per["NN"])
    if ci:
        out["ci"] = {k: bootstrap_ci(per[k]) for k in (*METRIC_NAMES, "mAP")}
    out["pr"] = [float(x) for x in np.mean(per["pr"], axis=0)]
    cls = np.asarray(per["_class"])
    out["per_class"] = {str(c): {"NN": float(np.mean(np.asarray(per["NN"])[cls == c])),
                                 "FT": float(np.mean(np.asarray(per["FT"])[cls == c])), "n": int((cls == c).sum())}
                        for c in dict.fromkeys(per["_class"])}
    return out


def bootstrap_ci(values, *, level: float = 0.95, n_boot: int = BOOTSTRAP, seed: int = 0) -> list[float]:
    """``[low, high]``: the percentile bootstrap interval of the mean of ``values`` (per-query
    scores), from ``n_boot`` resamples with replacement (seeded, so a report is repeatable).

    Parameters
    ----------
    values : (n,) array_like of float
        One score per query.
    level : float, default 0.95
        The interval's coverage: the quantiles ``(1 - level) / 2`` and ``(1 + level) / 2`` of the
        resampled means.
    n_boot : int, default :data:`BOOTSTRAP`
        How many resamples (1000).
    seed : int, default 0
        The seed of :func:`numpy.random.default_rng`.

    Returns
    -------
    list of float
        ``[low, high]``; ``[v, v]`` for a single value ``v`` and ``[nan, nan]`` for none.

    References
    ----------
    .. [1] B. Efron, R. J. Tibshirani, *An Introduction to the Bootstrap*, Chapman & Hall, 1993.

    Examples
    --------
    >>> bootstrap_ci([0.0, 1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0])  # the NN of eight queries, mean 0.75
    [0.5, 1.0]
    >>> bootstrap_ci([0.5]), bootstrap_ci([])
    ([0.5, 0.5], [nan, nan])
    """
    v = np.asarray(values, dtype=np.float64)
    if len(v) < 2:
        return [float(v.mean()), float(v.mean())] if len(v) else [float("nan")] * 2
    rng = np.random.default_rng(seed)
    means = v[rng.integers(0, len(v), size=(n_boot, len(v)))].mean(axis=1)
    a = (1 - level) / 2
    lo, hi = np.quantile(means, [a, 1 - a])
    return [float(lo), float(hi)]


def evaluate_retrieval(X: np.ndarray, labels, distance: str = "euclidean") -> tuple[dict[str, float], np.ndarray]:
    """Distances between the rows of ``X``, then :func:`retrieval_metrics`: ``(metrics, D)``.

    Parameters
    ----------
    X : (n, d) array_like of float
        One descriptor vector per shape.
    labels : (n,) array_like
        The class of each shape.
    distance : str, default "euclidean"
        A distance :func:`~specdesc.evaluation.pairwise_distances` knows.

    Returns
    -------
    metrics : dict
        :func:`retrieval_metrics` of ``D`` (with bootstrap intervals, ``ci``).
    D : (n, n) ndarray of float64
        The distances.

    Raises
    ------
    SpecdescError
        An unknown distance or features it cannot compare, or what :func:`retrieval_metrics` refuses
        (fewer than two shapes, a label count that is not ``n``, non-finite distances).

    See Also
    --------
    retrieve : the same from a FeatureSet.

    Examples
    --------
    >>> import numpy as np
    >>> X = np.array([[0.0], [1.0], [10.0], [11.0]])
    >>> m, D = evaluate_retrieval(X, ["a", "a", "b", "b"])
    >>> D.shape, m["NN"], m["mAP"], m["n_classes"]
    ((4, 4), 1.0, 1.0, 2)
    """
    D = pairwise_distances(X, distance)
    return retrieval_metrics(D, labels), D


def evaluate_cross_retrieval(Xq: np.ndarray, query_labels, Xdb: np.ndarray, db_labels, distance: str = "euclidean",
                             own=None) -> tuple[dict[str, float], np.ndarray]:
    """Distances from the rows of ``Xq`` to those of ``Xdb``, then :func:`cross_retrieval_metrics`.

    Parameters
    ----------
    Xq : (n_queries, d) array_like of float
        The queries' descriptor vectors.
    query_labels : (n_queries,) array_like
        The class of each query.
    Xdb : (n_db, d) array_like of float
        The database's descriptor vectors.
    db_labels : (n_db,) array_like
        The class of each database shape.
    distance : str, default "euclidean"
        A distance :func:`~specdesc.evaluation.pairwise_distances` knows.
    own : (n_queries,) sequence of int, optional
        The database row of each query's own shape (-1: none), for ``self_match``.

    Returns
    -------
    metrics : dict
        :func:`cross_retrieval_metrics` of ``D``.
    D : (n_queries, n_db) ndarray of float64
        The distances.

    Raises
    ------
    SpecdescError
        An unknown distance, features it cannot compare or with different widths, or what
        :func:`cross_retrieval_metrics` refuses.

    See Also
    --------
    retrieve_across : the same from two FeatureSets, ``own`` matched by name.

    Examples
    --------
    >>> import numpy as np
    >>> Xdb = np.array([[0.0], [1.0], [10.0], [11.0]])
    >>> m, D = evaluate_cross_retrieval(np.array([[0.4], [10.3]]), ["a", "b"], Xdb, ["a", "a", "b", "b"],
    ...                                 own=[0, 3])
    >>> D.shape, m["NN"], m["self_match"]
    ((2, 4), 1.0, 0.5)
    """
    D = pairwise_distances(Xq, distance, Y=Xdb)
    return cross_retrieval_metrics(D, query_labels, db_labels, own=own), D


#: what :func:`retrieve` and :func:`retrieve_across` keep of the metrics
KEPT = (*METRIC_NAMES, "mAP", "pr", "per_class", "ci", "n_classes", "warnings", "self_match")


def retrieve(fs, distance: str = "euclidean") -> tuple[dict, np.ndarray | None]:
    """The Princeton Shape Benchmark's metrics of a :class:`~specdesc.features.FeatureSet` (each shape
    a query against the others) and its distance matrix.

    Parameters
    ----------
    fs : FeatureSet
        A dataset's matrix of one descriptor (:func:`specdesc.pipeline.compute_features`).
    distance : str, default "euclidean"
        A distance :func:`~specdesc.evaluation.pairwise_distances` knows (``euclidean``, ``cosine``,
        ``wesd``, ...).

    Returns
    -------
    entry : dict
        ``n_shapes`` and ``n_failed`` (the shapes described and the ones that failed), and with at
        least two shapes described the metrics of :func:`retrieval_metrics`: ``NN``, ``FT``, ``ST``,
        ``E``, ``DCG``, ``mAP``, ``pr``, ``per_class``, ``ci``, ``n_classes`` (and ``warnings``).
    D : (n, n) ndarray or None
        The distances; None with fewer than two shapes described (and only the counts in ``entry``).

    Raises
    ------
    SpecdescError
        An unknown distance, or features that the distance cannot compare.

    See Also
    --------
    retrieval_metrics : the definitions, on a distance matrix.
    retrieve_across : transformed shapes or point clouds against a clean database.

    Examples
    --------
    >>> from specdesc.pipeline import compute_features
    >>> from specdesc.datasets import Synthetic
    >>> fs = compute_features(Synthetic(n_classes=2, per_class=3), ["shapedna"], cache=False,
    ...                       feature_cache=False, progress=False)["shapedna"]
    >>> entry, D = retrieve(fs)
    >>> entry["n_shapes"], D.shape, 0.0 <= entry["mAP"] <= 1.0
    (6, (6, 6), True)
    """
    entry = {"n_shapes": fs.n_shapes, "n_failed": fs.n_failed}
    if fs.n_shapes < 2:
        return entry, None
    m, D = evaluate_retrieval(fs.X, fs.labels, distance)
    entry.update({k: m[k] for k in KEPT if k in m})
    return entry, D


def retrieve_across(queries, database, distance: str = "euclidean") -> tuple[dict, np.ndarray]:
    """PSB metrics of the shapes of ``queries`` ranked against those of ``database`` (two FeatureSets:
    point clouds against meshes, transformed shapes against clean ones): class-level relevance, every
    database shape ranked, the query's own among them, and ``self_match``, how often the nearest
    database shape is the query's own (matched by name).

    Parameters
    ----------
    queries : FeatureSet
        The query shapes' features (a transformed or sampled copy of the database's dataset).
    database : FeatureSet
        The database's features, of the same descriptor.
    distance : str, default "euclidean"
        A distance :func:`~specdesc.evaluation.pairwise_distances` knows.

    Returns
    -------
    entry : dict
        ``n_queries``, ``n_database``, ``n_failed`` (the shapes either set failed on) and the metrics
        of :func:`cross_retrieval_metrics`: ``NN``, ``FT``, ``ST``, ``E``, ``DCG``, ``mAP``, ``pr``,
        ``per_class``, ``ci`` and ``self_match`` (NaN when no query's name is in the database).
    D : (n_queries, n_database) ndarray of float64
        The distances.

    Raises
    ------
    SpecdescError
        An unknown distance or features it cannot compare, an empty set, or no query of a class the
        database holds.

    See Also
    --------
    retrieve : each shape of one FeatureSet against the others.
    specdesc.evaluation.against_clean : the SHREC'10 scores built on this.

    Examples
    --------
    >>> import numpy as np
    >>> from specdesc.features import FeatureSet
    >>> db = FeatureSet("toy", {}, np.array([[0.0], [1.0], [10.0], [11.0]]), np.array(["a0", "a1", "b0", "b1"]),
    ...                 np.array(["a", "a", "b", "b"]))
    >>> moved = FeatureSet("toy", {}, np.array([[0.9], [10.2]]), np.array(["a1", "b0"]), np.array(["a", "b"]))
    >>> entry, D = retrieve_across(moved, db)
    >>> entry["n_queries"], entry["n_database"], D.shape, entry["NN"], entry["self_match"]
    (2, 4, (2, 4), 1.0, 1.0)
    """
    row = {n: j for j, n in enumerate(database.names)}
    own = np.array([row.get(n, -1) for n in queries.names], dtype=np.int64)
    m, D = evaluate_cross_retrieval(queries.X, queries.labels, database.X, database.labels, distance, own=own)
    entry = {"n_queries": queries.n_shapes, "n_database": database.n_shapes,
             "n_failed": queries.n_failed + database.n_failed, **{k: m[k] for k in KEPT if k in m}}
    return entry, D
