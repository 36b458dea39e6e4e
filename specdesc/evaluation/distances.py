"""Pairwise distances between descriptor vectors."""

from __future__ import annotations

import numpy as np
from scipy.spatial.distance import cdist

from ..errors import SpecdescError

METRICS = {"euclidean": "euclidean", "l2": "euclidean", "l1": "cityblock", "cityblock": "cityblock", "cosine": "cosine"}


def pairwise_distances(X: np.ndarray, metric: str = "euclidean") -> np.ndarray:
    """(n, n) distances between the rows of ``X``: ``euclidean`` (default), ``l1`` or ``cosine``."""
    if metric not in METRICS:
        raise SpecdescError(f"unknown distance {metric!r}; choose one of euclidean, l1, cosine")
    X = np.asarray(X, dtype=np.float64)
    if X.ndim != 2:
        raise SpecdescError(f"features must be a 2-D array (n_shapes, d), got shape {X.shape}")
    D = cdist(X, X, metric=METRICS[metric])
    np.fill_diagonal(D, 0.0)
    return D
