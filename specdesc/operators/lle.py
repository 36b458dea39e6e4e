"""The locally-linear-embedding operator (Roweis and Saul 2000): ``M = (I - W)^T (I - W)``, ``B = I``."""

from __future__ import annotations

from typing import Annotated

import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError
from ..registry import AT_LEAST_ONE, POSITIVE
from .base import register_operator

#: sklearn's default regularization of the local Gram matrices
LLE_REG = 1e-3


def reconstruction_weights(points: np.ndarray, indptr: np.ndarray, nbrs: np.ndarray, reg: float) -> np.ndarray:
    """The weights (CSR data, rows summing to 1) that best rebuild each point from its neighbours.

    For point ``i`` with neighbours ``N(i)`` (``nbrs[indptr[i]:indptr[i+1]]``): ``Z = X_N - x_i``,
    ``C = Z Z^T + reg * trace(Z Z^T) I`` (the neighbours outnumber the dimensions, so ``Z Z^T`` is
    singular), ``C w = 1``, ``w / sum(w)``. Points of one neighbour count are solved together.
    """
    counts = np.diff(indptr)
    out = np.empty(len(nbrs))
    for k in np.unique(counts):
        rows = np.flatnonzero(counts == k)
        at = indptr[rows][:, None] + np.arange(k)[None, :]
        Z = points[nbrs[at]] - points[rows][:, None, :]  # (m, k, 3)
        C = Z @ Z.transpose(0, 2, 1)
        tr = np.trace(C, axis1=1, axis2=2)
        C += (reg * np.where(tr > 0, tr, 1.0))[:, None, None] * np.eye(k)[None]
        w = np.linalg.solve(C, np.ones((len(rows), k, 1)))[..., 0]
        out[at] = w / w.sum(axis=1, keepdims=True)
    return out


def lle_matrices(points: np.ndarray, indptr: np.ndarray, nbrs: np.ndarray, reg: float, source):
    n = len(points)
    if (np.diff(indptr) < 1).any():
        i = int(np.flatnonzero(np.diff(indptr) < 1)[0])
        raise SpecdescError(f"vertex {i} has no neighbour; remove isolated vertices first (clean_mesh)", source)
    W = sp.csr_matrix((reconstruction_weights(points, indptr, nbrs, reg), nbrs, indptr), shape=(n, n))
    R = sp.identity(n, format="csr") - W
    return (R.T @ R).tocsc(), sp.identity(n, format="csc")


@register_operator("lle", area_mass=False)
def lle(mesh, *, reg: Annotated[float, POSITIVE] = LLE_REG):
    """LLE's ``M = (I - W)^T (I - W)`` with each vertex rebuilt from its 1-ring, and ``B = I``.

    ``M`` is positive semidefinite and its rows of ``I - W`` sum to 0, so the constants (one per
    connected component) are its null space, as for the other operators; its next eigenvectors
    are LLE's embedding coordinates (Roweis and Saul 2000), its eigenvalues the reconstruction
    errors of those embeddings, dimensionless and unchanged by a rigid motion or a uniform scaling.

    Parameters
    ----------
    mesh : Mesh
    reg : float, default 1e-3
        Regularization of each local Gram matrix, relative to its trace (scikit-learn's default).
    """
    A = mesh.adjacency()
    A.sort_indices()
    return lle_matrices(mesh.verts, A.indptr, A.indices, reg, mesh.name)


@register_operator("lle", kind="pointcloud", area_mass=False)
def lle_points(cloud, *, reg: Annotated[float, POSITIVE] = LLE_REG, n_neighbors: Annotated[int, AT_LEAST_ONE] = 10):
    """LLE's ``M`` with each point rebuilt from its ``n_neighbors`` nearest (not symmetrized, as in
    Roweis and Saul), and ``B = I``."""
    from scipy.spatial import cKDTree

    k = n_neighbors
    if cloud.n_points <= k:
        raise SpecdescError(f"{cloud.n_points} points: LLE with n_neighbors={k} needs at least {k + 1}", cloud.name)
    _, idx = cKDTree(cloud.points).query(cloud.points, k=k + 1)
    nbrs = idx[:, 1:].ravel()  # duplicates are merged by cleaning, so a point is its own nearest
    return lle_matrices(cloud.points, np.arange(0, cloud.n_points * k + 1, k), nbrs, reg, cloud.name)
