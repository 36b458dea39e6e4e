"""LESI's operator: the heat-kernel weighted graph Laplacian, of a mesh's 1-ring edges or of a point
cloud's k-nearest-neighbour graph (Belkin and Niyogi's Laplacian Eigenmap graph)."""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError
from ..registry import AT_LEAST_ONE, POSITIVE, Range
from .base import register_operator

#: how ``t`` follows from the edge lengths when it is not given
T_RULES = ("dmax", "median")


def heat_kernel_weights(verts: np.ndarray, edges: np.ndarray, t: float | None = None,
                        t_rule: str = "dmax") -> tuple[np.ndarray, float]:
    """Weights ``w_ij = exp(-|x_i - x_j|^2 / t)`` of ``edges`` and the ``t`` used.

    Without ``t``: ``t_rule="dmax"`` takes ``t = 2 * dmax**2`` with ``dmax`` the longest edge
    (Bashiri et al., eq. 7), so that every weight lies in ``[exp(-1/2), 1]``; ``"median"`` takes
    ``t = 2 * dmed**2`` with ``dmed`` the median edge length, so that one long edge does not flatten
    every weight towards 1. Either rule is unchanged by uniform scaling.
    """
    d2 = np.sum((verts[edges[:, 0]] - verts[edges[:, 1]]) ** 2, axis=1)
    if t is None:
        t = 2.0 * float(d2.max() if t_rule == "dmax" else np.median(d2))
    if not t > 0:
        raise SpecdescError(f"heat-kernel parameter t must be positive, got {t} (all edges of zero length?)")
    return np.exp(-d2 / t), float(t)


def laplacian(n: int, edges: np.ndarray, w: np.ndarray, source: str | None,
              alpha: float = 0.0) -> tuple[sp.csc_matrix, sp.csc_matrix]:
    """``(D - W, D)`` of the undirected graph with ``edges`` (each once) weighted ``w``; with
    ``alpha``, of Coifman and Lafon's ``W_alpha = Q^-alpha W Q^-alpha`` (``Q`` the degrees of ``W``)."""
    deg = np.bincount(edges[:, 0], w, n) + np.bincount(edges[:, 1], w, n)
    if (deg <= 0).any():
        i = int(np.flatnonzero(deg <= 0)[0])
        raise SpecdescError(f"vertex {i} has no edge; remove isolated vertices first (clean_mesh)", source)
    if alpha:
        w = w / (deg[edges[:, 0]] * deg[edges[:, 1]]) ** alpha
        deg = np.bincount(edges[:, 0], w, n) + np.bincount(edges[:, 1], w, n)
    W = sp.coo_matrix((w, (edges[:, 0], edges[:, 1])), shape=(n, n))
    W = (W + W.T).tocsc()
    D = sp.diags(deg, format="csc")
    return (D - W).tocsc(), D


@register_operator("graph", area_mass=False, length_params={"t": 2})
def graph(mesh, *, t: Annotated[float, POSITIVE] | None = None, t_rule: Literal[T_RULES] = "dmax",
          alpha: Annotated[float, Range(0, 1)] = 0.0):
    """Heat-kernel graph Laplacian ``L = D - W`` and degree matrix ``D`` (Bashiri et al.).

    On a mesh the graph's edges are the unique undirected sides of its faces (a quad contributes
    its 4 sides, no diagonal). Isolated vertices must have been removed (cleaning does it): they
    would make ``D`` singular. On a point cloud, see :func:`graph_knn`.

    Parameters
    ----------
    mesh : Mesh
    t : float, optional
        Heat-kernel width; default from ``t_rule``.
    t_rule : {"dmax", "median"}, default "dmax"
        ``2 * dmax**2`` (the paper's) or ``2 * median**2`` of the edge lengths.
    alpha : float in [0, 1], default 0
        The diffusion-map normalization (Coifman and Lafon 2006): the problem becomes
        ``(D_a - W_a) y = mu D_a y`` with ``W_a = Q^-a W Q^-a``, ``Q`` the degrees of ``W`` and
        ``D_a`` those of ``W_a``. 0 is LESI's operator exactly; 1 removes, in the limit of a
        kernel narrow against the shape, the dependence on the density of the samples.

    Returns
    -------
    A : (n, n) sparse
        ``L = D - W``, positive semidefinite, rows summing to zero.
    B : (n, n) sparse diagonal
        ``D = diag(W 1)``.
    """
    e = mesh.edges
    w, _ = heat_kernel_weights(mesh.verts, e, t, t_rule)
    return laplacian(mesh.n_verts, e, w, mesh.name, alpha)


def knn_edges(points: np.ndarray, k: int) -> np.ndarray:
    """(n_edges, 2) undirected edges ``i < j`` of the symmetrized kNN graph: ``j`` among the ``k``
    nearest neighbours of ``i``, or ``i`` among those of ``j`` (``scipy.spatial.cKDTree``)."""
    from scipy.spatial import cKDTree

    from ..mesh.core import unique_rows

    n = len(points)
    _, idx = cKDTree(points).query(points, k=k + 1)
    rows = np.repeat(np.arange(n), k + 1)
    cols = idx.ravel()
    keep = rows != cols  # a point is its own nearest neighbour
    a, b = rows[keep], cols[keep]
    e = np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1)
    return unique_rows(e, n)


@register_operator("graph", kind="pointcloud", area_mass=False, length_params={"t": 2})
def graph_knn(cloud, *, n_neighbors: Annotated[int, AT_LEAST_ONE] = 10, t: Annotated[float, POSITIVE] | None = None,
              t_rule: Literal[T_RULES] = "dmax", alpha: Annotated[float, Range(0, 1)] = 0.0):
    """The Laplacian Eigenmap graph of a point cloud (Belkin and Niyogi 2003): ``L = D - W``, ``D``.

    The graph joins each point to its ``k = n_neighbors`` nearest neighbours, symmetrized (an edge
    when either end is among the other's ``k`` nearest), weighted ``exp(-|x_i - x_j|^2 / t)`` with the paper's
    rule carried over: ``t = 2 * dmax**2``, ``dmax`` the longest kNN edge. A graph in several
    pieces (clusters farther apart than their k-th neighbours) gives one zero eigenvalue per piece,
    dropped as on meshes.

    Parameters
    ----------
    cloud : PointCloud
    n_neighbors : int, default 10
        ``k``, the neighbours per point (the name robust's point-cloud Laplacian uses too; ``k`` is
        :func:`~specdesc.compute_spectrum`'s number of eigenvalues).
    t : float, optional
        Heat-kernel width; default from ``t_rule``.
    t_rule : {"dmax", "median"}, default "dmax"
        ``2 * dmax**2`` or ``2 * median**2`` of the kNN edge lengths.
    alpha : float in [0, 1], default 0
        The diffusion-map normalization, as on meshes (:func:`graph`).
    """
    k = n_neighbors
    if cloud.n_points <= k:
        raise SpecdescError(f"{cloud.n_points} points: a {k}-nearest-neighbour graph needs at least {k + 1}",
                            cloud.name)
    e = knn_edges(cloud.points, int(k))
    w, _ = heat_kernel_weights(cloud.points, e, t, t_rule)
    return laplacian(cloud.n_points, e, w, cloud.name, alpha)
