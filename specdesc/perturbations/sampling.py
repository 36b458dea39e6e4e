"""A mesh seen as a point cloud: :func:`specdesc.sample_points` as a transformation, so that a
dataset of meshes becomes one of point clouds, cached like the perturbed meshes."""

from __future__ import annotations

from typing import Annotated, Literal

from ..mesh.core import Mesh
from ..mesh.pointcloud import PointCloud
from ..mesh.sampling import METHODS, sample_points
from ..registry import AT_LEAST_ONE
from .base import register_perturbation


@register_perturbation("sample_points", keep=True, label="point sampling")
def to_points(mesh: Mesh | PointCloud, *, n_points: Annotated[int, AT_LEAST_ONE] | None = 5000, method: Literal[METHODS] = "uniform",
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
    if isinstance(mesh, PointCloud):  # a subset of its points, whatever the method
        return sample_points(mesh, n_points, seed=seed, method="uniform")
    return sample_points(mesh, n_points, seed=seed, method=method)
