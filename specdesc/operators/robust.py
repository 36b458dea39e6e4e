"""The intrinsic-Delaunay ("robust") Laplacian of Sharp & Crane (2020)."""

from __future__ import annotations

import numpy as np

from . import register_operator


@register_operator("robust")
def robust(mesh, *, mollify_factor: float = 1e-5):
    """Robust Laplacian and lumped mass for nonmanifold and badly triangulated meshes.

    Sharp, N. and Crane, K. (2020), "A Laplacian for Nonmanifold Triangle Meshes", SGP, through the
    ``robust-laplacian`` package.

    Parameters
    ----------
    mesh : Mesh
        Polygons are fan-triangulated.
    mollify_factor : float, default 1e-5
        Intrinsic mollification amount, relative to the mean edge length.

    Returns
    -------
    A : (n, n) sparse, positive semidefinite
    B : (n, n) sparse diagonal, lumped mass
    """
    import robust_laplacian as rl

    L, M = rl.mesh_laplacian(
        np.ascontiguousarray(mesh.verts), np.ascontiguousarray(mesh.triangles), mollify_factor=mollify_factor
    )
    return L, M
