"""A dataset's shapes in another representation: sampled as point clouds."""

from __future__ import annotations

from .base import Dataset
from .transformed import PerturbedDataset


def as_point_clouds(dataset: Dataset, n_points: int | None = 5000, method: str = "uniform", seed: int = 0,
                    cache=True) -> PerturbedDataset:
    """Every shape of ``dataset`` as a point cloud on its surface (:func:`specdesc.sample_points`).

    Parameters
    ----------
    dataset : Dataset
        The shapes to sample (meshes, or point clouds to subsample).
    n_points : int or None, default 5000
        Points per shape; ``None`` with ``method="vertices"`` keeps every vertex. A shape that is a
        point cloud already keeps a seeded subset of ``n_points`` of its points (all, if it has fewer).
    method : {"uniform", "poisson", "vertices"}, default "uniform"
    seed : int, default 0
        The run's seed; each shape gets its own from it and its name.
    cache : bool or path, default True
        Where the clouds are cached (True: ``$SPECDESC_CACHE/meshes``, beside the transformed meshes).

    Returns
    -------
    PerturbedDataset
        A dataset of the same records whose ``kind`` is ``"pointcloud"``, named for its sampling
        (``"synthetic (5000 uniform points)"``).

    Raises
    ------
    SpecdescError
        A bad ``n_points`` or ``method``; when a shape is loaded, a shape that cannot be sampled.

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> clouds = as_point_clouds(Synthetic(n_classes=2, per_class=3), n_points=200, cache=False)
    >>> clouds.name, clouds.kind, len(clouds)
    ('synthetic (200 uniform points)', 'pointcloud', 6)
    >>> clouds.load(clouds.records()[0])
    PointCloud(n_points=200, with normals, name='synthetic:capsule0 (200 uniform samples)')
    """
    out = PerturbedDataset(dataset, "sample_points", {"n_points": n_points, "method": method}, seed=seed, cache=cache)
    out.name = f"{dataset.name} ({'all' if n_points is None else n_points} {method} points)"
    return out
