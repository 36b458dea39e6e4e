"""The SHREC'10 robustness measures on feature sets (Bronstein et al. 2010): transformed shapes
queried against the clean database, and how far each descriptor moved."""

from __future__ import annotations

import numpy as np

from .distances import pairwise_distances
from .retrieval import retrieve_across


def within_class_scale(clean, distance: str = "euclidean") -> float:
    """The median distance between two clean shapes of one class (what displacements are divided by);
    NaN when no class has two shapes."""
    D = pairwise_distances(clean.X, distance)
    lab = np.asarray(clean.labels)
    same = np.triu(lab[:, None] == lab[None, :], k=1)
    return float(np.median(D[same])) if same.any() else float("nan")


def displacement(clean, moved, distance: str = "euclidean", scale: float | None = None) -> np.ndarray:
    """Per shape described in both, ``d(x', x)`` over the clean set's median within-class distance."""
    row = {n: i for i, n in enumerate(clean.names)}
    pairs = [(row[n], j) for j, n in enumerate(moved.names) if n in row]
    if not pairs:
        return np.zeros(0)
    i, j = np.asarray(pairs).T
    d = np.array([pairwise_distances(moved.X[b:b + 1], distance, Y=clean.X[a:a + 1])[0, 0] for a, b in zip(i, j)])
    return d / (within_class_scale(clean, distance) if scale is None else scale)


def against_clean(clean, moved, distance: str = "euclidean", scale: float | None = None) -> dict:
    """The SHREC'10 scores of one transformed set: its shapes queried against the clean database
    (NN, FT, ST, E, DCG, mAP, own first) and their normalized displacement (mean, median, max);
    NaN scores when no transformed shape was described."""
    out = {"n_queries": moved.n_shapes, "n_failed": moved.n_failed}
    if moved.n_shapes == 0 or clean.n_shapes == 0:
        return {**out, **{k: float("nan") for k in ("NN", "FT", "mAP", "self_match", "displacement")}}
    entry, _ = retrieve_across(moved, clean, distance)
    disp = displacement(clean, moved, distance, scale)
    return {**out, **{k: entry[k] for k in ("NN", "FT", "ST", "E", "DCG", "mAP", "self_match", "per_class")},
            "displacement": float(disp.mean()), "displacement_median": float(np.median(disp)),
            "displacement_max": float(disp.max())}
