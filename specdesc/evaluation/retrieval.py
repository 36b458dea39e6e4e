"""Shape-retrieval metrics as the Princeton Shape Benchmark computes them.

For every query: the query itself is excluded, the other shapes are ranked by distance (ties by
index), and with ``r = class size - 1``:

* NN: 1 if the first result is of the query's class;
* FT (first tier): relevant results among the top ``r``, over ``r``;
* ST (second tier): relevant results among the top ``2r``, over ``r``;
* E (e-measure): the F-measure of the first ``min(32, n - 1)`` results, ``P = hits / that count``,
  ``R = hits / r``, ``E = 2PR / (P + R)``;
* DCG: ``G_1 + sum_{i>=2} G_i / log2(i)`` with ``G_i = 1`` for a relevant i-th result, over the
  same sum for an ideal ranking.

Each is averaged over all queries. Shapes alone in their class (``r = 0``) have nothing to
retrieve; they are left out of the averages, and the count is reported.
"""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from .distances import pairwise_distances

METRIC_NAMES = ("NN", "FT", "ST", "E", "DCG")


def retrieval_metrics(D: np.ndarray, labels, *, e_count: int = 32) -> dict[str, float]:
    """NN, FT, ST, E and DCG of a distance matrix ``D`` (n, n) and class ``labels`` (n,).

    Returns a dict with those keys plus ``n_queries`` (queries averaged over).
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
    per = {k: [] for k in METRIC_NAMES}
    m_e = min(e_count, n - 1)
    for q in range(n):
        r = int(sizes[lab[q]] - 1)
        if r == 0:
            continue
        others = np.delete(np.arange(n), q)
        order = others[np.argsort(D[q, others], kind="stable")]
        rel = (lab[order] == lab[q]).astype(np.float64)
        per["NN"].append(rel[0])
        per["FT"].append(rel[:r].sum() / r)
        per["ST"].append(rel[: 2 * r].sum() / r)
        hits = rel[:m_e].sum()
        p, rc = hits / m_e, hits / r
        per["E"].append(0.0 if hits == 0 else 2 * p * rc / (p + rc))
        disc = np.ones(n - 1)
        disc[1:] = 1.0 / np.log2(np.arange(2, n))
        per["DCG"].append(float((rel * disc).sum() / disc[:r].sum()))
    if not per["NN"]:
        raise SpecdescError("every class has a single shape: nothing to retrieve")
    out = {k: float(np.mean(v)) for k, v in per.items()}
    out["n_queries"] = len(per["NN"])
    return out


def evaluate_retrieval(X: np.ndarray, labels, distance: str = "euclidean") -> tuple[dict[str, float], np.ndarray]:
    """Distances between the rows of ``X``, then :func:`retrieval_metrics`: ``(metrics, D)``."""
    D = pairwise_distances(X, distance)
    return retrieval_metrics(D, labels), D
