"""A mesh seen as a point cloud: :func:`specdesc.sample_points` as a transformation, so that a
dataset of meshes becomes one of point clouds, cached like the perturbed meshes."""

from __future__ import annotations

import numpy as np

from ..mesh.core import Mesh
from ..mesh.pointcloud import PointCloud
from ..mesh.sampling import sample_points
from . import register_perturbation


@register_perturbation("sample_points")
def to_points(mesh: Mesh | PointCloud, *, n_points: int | None = 5000, method: str = "uniform",
              seed: int = 0) -> PointCloud:
    """``n_points`` points on the surface of ``mesh`` (see :func:`specdesc.sample_points`).

    A shape that is a point cloud already (a folder of point-cloud files) keeps a seeded random
    subset of ``n_points`` of its points, or all of them when it has no more.

    Parameters
    ----------
    mesh : Mesh or PointCloud
    n_points : int, default 5000
        ``method="vertices"``: None keeps every vertex.
    method : {"uniform", "poisson", "vertices"}, default "uniform"
    seed : int
    """
    if isinstance(mesh, PointCloud):
        if n_points is None or n_points >= mesh.n_points:
            return mesh
        keep = np.sort(np.random.default_rng(seed).choice(mesh.n_points, size=int(n_points), replace=False))
        return mesh.select(keep)
    return sample_points(mesh, n_points, seed=seed, method=method)
