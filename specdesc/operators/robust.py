"""The "robust" Laplacians of Sharp & Crane (2020): intrinsic Delaunay on meshes, the tufted cover
on point clouds."""

from __future__ import annotations

from typing import Annotated

import numpy as np

from ..errors import SpecdescError
from ..registry import AT_LEAST_ONE, NON_NEGATIVE
from .base import register_operator


@register_operator("robust")
def robust(mesh, *, mollify_factor: Annotated[float, NON_NEGATIVE] = 1e-5):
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


@register_operator("robust", kind="pointcloud")
def robust_points(cloud, *, mollify_factor: Annotated[float, NON_NEGATIVE] = 1e-5,
                  n_neighbors: Annotated[int, AT_LEAST_ONE] = 30):
    """The point-cloud Laplacian of Sharp & Crane (2020): a local Delaunay triangulation of each
    point's neighbours in its tangent plane, the tufted cover of their union, its intrinsic
    Delaunay Laplacian and lumped mass (which sums to about the surface's area).

    Parameters
    ----------
    cloud : PointCloud
    mollify_factor : float, default 1e-5
    n_neighbors : int, default 30
        Neighbours of each point whose tangent-plane triangulation it takes part in.

    The points are handed to robust-laplacian centred on their centroid and in the order of their
    distance from it, and the matrices put back in the cloud's order: measured on 1,500 samples
    of a blob, the library's own eigenvalues moved by 1.8% when the cloud was translated by
    (3, -2, 0.5) and by 7e-5 when its points were shuffled; centred and so ordered, both
    differences are at rounding level (1e-14; a rotation changes them by 1e-15 at 1,500 points,
    8e-6 at 10,000, where rounding flips near-degenerate Delaunay edges).

    Raises
    ------
    SpecdescError
        Fewer than ``n_neighbors + 1`` points, or collinear points (a line has no tangent plane;
        the ``graph`` operator takes a curve), before the C++ code would stop on them.
    """
    import robust_laplacian as rl

    if isinstance(n_neighbors, bool) or not isinstance(n_neighbors, (int, np.integer)) or n_neighbors < 2:
        raise SpecdescError(f"n_neighbors must be an integer >= 2, got {n_neighbors!r}", cloud.name)
    if cloud.n_points <= n_neighbors:
        raise SpecdescError(f"{cloud.n_points} points: the robust point-cloud Laplacian with n_neighbors="
                            f"{n_neighbors} needs at least {n_neighbors + 1}", cloud.name)
    if cloud.affine_rank() < 2:
        raise SpecdescError("the points are collinear: a line has no tangent plane, so the robust point-cloud "
                            "Laplacian cannot be built (the graph operator takes a curve)", cloud.name)
    c = cloud.points - cloud.points.mean(axis=0)
    order = np.argsort(np.einsum("ij,ij->i", c, c), kind="stable")  # an order rigid motions keep
    back = np.argsort(order)
    try:
        L, M = rl.point_cloud_laplacian(np.ascontiguousarray(c[order]), mollify_factor=mollify_factor,
                                        n_neighbors=int(n_neighbors))
    except RuntimeError as exc:  # geometry-central's asserts
        raise SpecdescError(f"robust-laplacian could not build the point-cloud Laplacian: {exc}", cloud.name) from None
    L, M = L.tocsr(), M.tocsr()
    return L[back][:, back], M[back][:, back]
