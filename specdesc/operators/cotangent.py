"""The cotangent Laplace-Beltrami operator (libigl) with a choice of mass matrix."""

from __future__ import annotations

import logging
from typing import Literal

import igl
import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError
from .base import register_operator

log = logging.getLogger(__name__)

#: the largest off-diagonal weight over the median one above which the cotangent weights are extreme
#: (16 of TOSCA's meshes, one in five: 27 to 504; a sliver of relative height 1e-7: ~1e7)
EXTREME_WEIGHTS = 1e6

MASS_TYPES = {
    "voronoi": igl.MASSMATRIX_TYPE_VORONOI,
    "barycentric": igl.MASSMATRIX_TYPE_BARYCENTRIC,
    "full": igl.MASSMATRIX_TYPE_FULL,
}


@register_operator("cotangent", drop_zero_area=True, instead={"pointcloud": "robust"})
def cotangent(mesh, *, mass: Literal["voronoi", "barycentric", "full"] = "voronoi"):
    """Cotangent stiffness and mass of a triangle mesh (polygons are fan-triangulated).

    Meshes only: cotangent weights need triangles, so a point cloud is refused before any work,
    the refusal naming ``robust``, whose point-cloud Laplacian gives the same kind of spectrum.

    Parameters
    ----------
    mesh : Mesh
    mass : {"voronoi", "barycentric", "full"}, default "voronoi"
        Lumped mixed-Voronoi mass (Meyer et al. 2003), lumped barycentric mass (one third of the
        incident triangle areas; LaPy's ``lump=True``) or the full linear-FEM mass matrix
        (LaPy's default).

    Returns
    -------
    A : (n, n) sparse
        Minus libigl's ``cotmatrix``, so that A is positive semidefinite.
    B : (n, n) sparse
        The mass matrix.
    """
    V = np.ascontiguousarray(mesh.verts)
    F = np.ascontiguousarray(mesh.triangles, dtype=np.int64)
    A = -igl.cotmatrix(V, F)
    B = igl.massmatrix(V, F, MASS_TYPES[mass])
    warn_extreme_weights(A, mesh.name)
    return A, B


def warn_extreme_weights(A, source: str | None) -> float:
    """Warn when the largest off-diagonal cotangent weight is more than :data:`EXTREME_WEIGHTS` times
    the median one (sliver triangles, whose angles near 0 or 180 degrees have huge cotangents, make
    the spectrum meaningless there); returns that ratio."""
    C = sp.coo_matrix(A)
    w = np.abs(C.data[C.row != C.col])
    w = w[w > 0]
    if not len(w):
        return 0.0
    ratio = float(w.max() / np.median(w))
    if ratio > EXTREME_WEIGHTS:
        log.warning("%s: the largest cotangent weight is %.2g times the median one (sliver triangles?): the cotangent "
                    "spectrum is unreliable on such triangles; the robust operator (operator='robust', Sharp and "
                    "Crane's intrinsic Delaunay Laplacian) is made for them", source or "mesh", ratio)
    return ratio
