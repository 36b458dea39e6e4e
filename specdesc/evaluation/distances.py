"""Pairwise distances between descriptor vectors."""

from __future__ import annotations

import numpy as np
from scipy.spatial.distance import cdist

from ..errors import SpecdescError

METRICS = {"euclidean": "euclidean", "l2": "euclidean", "l1": "cityblock", "cityblock": "cityblock", "cosine": "cosine"}


def pairwise_distances(X: np.ndarray, metric: str = "euclidean", Y: np.ndarray | None = None) -> np.ndarray:
    """(n, n) distances between the rows of ``X`` (or (n, m) from them to those of ``Y``):
    ``euclidean`` (default), ``l1`` or ``cosine``."""
    if metric not in METRICS:
        raise SpecdescError(f"unknown distance {metric!r}; choose one of euclidean, l1, cosine")
    X = np.asarray(X, dtype=np.float64)
    Z = X if Y is None else np.asarray(Y, dtype=np.float64)
    for A in (X, Z):
        if A.ndim != 2:
            raise SpecdescError(f"features must be a 2-D array (n_shapes, d), got shape {A.shape}")
    if X.shape[1] != Z.shape[1]:
        raise SpecdescError(f"queries have {X.shape[1]} features, the database {Z.shape[1]}")
    D = cdist(X, Z, metric=METRICS[metric])
    if Y is None:
        np.fill_diagonal(D, 0.0)
    return D
