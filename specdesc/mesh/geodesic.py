"""Geodesic distances along a mesh's edges (Dijkstra, ``scipy.sparse.csgraph``): what the
transformations that cut, scale or weld by distance along the surface measure with."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra


def edge_length_graph(x: np.ndarray, edges: np.ndarray) -> sp.csr_matrix:
    """The symmetric (n, n) graph of ``edges`` weighted by the Euclidean lengths of the edges between
    the points ``x``."""
    x = np.asarray(x, dtype=np.float64)
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    w = np.linalg.norm(x[e[:, 0]] - x[e[:, 1]], axis=1)
    n = len(x)
    G = sp.coo_matrix((w, (e[:, 0], e[:, 1])), shape=(n, n))
    return (G + G.T).tocsr()


def geodesic_distances(G: sp.csr_matrix, sources, limit: float = np.inf) -> np.ndarray:
    """(n,) distance along the graph ``G`` from the nearest of ``sources`` (inf beyond ``limit`` or
    in another component). An upper bound of the surface's geodesic distance: paths follow edges
    (at most sqrt(2) too long on a regular grid's diagonals, a few percent on irregular meshes)."""
    src = np.atleast_1d(np.asarray(sources, dtype=np.int64))
    return dijkstra(G, directed=False, indices=src, limit=float(limit), min_only=True)
