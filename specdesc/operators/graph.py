"""LESI's operator: the heat-kernel weighted graph Laplacian of the mesh's 1-ring edges."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError
from . import register_operator


def heat_kernel_weights(verts: np.ndarray, edges: np.ndarray, t: float | None = None) -> tuple[np.ndarray, float]:
    """Weights ``w_ij = exp(-|x_i - x_j|^2 / t)`` of ``edges`` and the ``t`` used.

    ``t`` defaults to ``2 * dmax**2`` with ``dmax`` the longest edge (Bashiri et al., eq. 7), so that
    every weight lies in ``[exp(-1/2), 1]`` and the weights do not change under uniform scaling.
    """
    d2 = np.sum((verts[edges[:, 0]] - verts[edges[:, 1]]) ** 2, axis=1)
    if t is None:
        t = 2.0 * float(d2.max())
    if not t > 0:
        raise SpecdescError(f"heat-kernel parameter t must be positive, got {t} (all edges of zero length?)")
    return np.exp(-d2 / t), float(t)


@register_operator("graph", area_mass=False)
def graph(mesh, *, t: float | None = None):
    """Heat-kernel graph Laplacian ``L = D - W`` and degree matrix ``D`` (Bashiri et al.).

    The graph's edges are the unique undirected sides of the mesh's faces (a quad contributes
    its 4 sides, no diagonal). Isolated vertices must have been removed (cleaning does it): they
    would make ``D`` singular.

    Parameters
    ----------
    mesh : Mesh
    t : float, optional
        Heat-kernel width; default ``2 * dmax**2``.

    Returns
    -------
    A : (n, n) sparse
        ``L = D - W``, positive semidefinite, rows summing to zero.
    B : (n, n) sparse diagonal
        ``D = diag(W 1)``.
    """
    e = mesh.edges
    n = mesh.n_verts
    w, _ = heat_kernel_weights(mesh.verts, e, t)
    W = sp.coo_matrix((w, (e[:, 0], e[:, 1])), shape=(n, n))
    W = (W + W.T).tocsc()
    deg = np.asarray(W.sum(axis=1)).ravel()
    if (deg <= 0).any():
        i = int(np.flatnonzero(deg <= 0)[0])
        raise SpecdescError(f"vertex {i} has no edge; remove isolated vertices first (clean_mesh)", mesh.name)
    D = sp.diags(deg, format="csc")
    return (D - W).tocsc(), D
