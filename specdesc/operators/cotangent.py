"""The cotangent Laplace-Beltrami operator (libigl) with a choice of mass matrix."""

from __future__ import annotations

import igl
import numpy as np

from ..errors import SpecdescError
from . import register_operator

MASS_TYPES = {
    "voronoi": igl.MASSMATRIX_TYPE_VORONOI,
    "barycentric": igl.MASSMATRIX_TYPE_BARYCENTRIC,
    "full": igl.MASSMATRIX_TYPE_FULL,
}


@register_operator("cotangent", drop_zero_area=True, instead={"pointcloud": "robust"})
def cotangent(mesh, *, mass: str = "voronoi"):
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
    if mass not in MASS_TYPES:
        raise SpecdescError(f"unknown mass type {mass!r}; choose one of {', '.join(MASS_TYPES)}")
    V = np.ascontiguousarray(mesh.verts)
    F = np.ascontiguousarray(mesh.triangles, dtype=np.int64)
    A = -igl.cotmatrix(V, F)
    B = igl.massmatrix(V, F, MASS_TYPES[mass])
    return A, B
