"""From a mesh to a point cloud: area-weighted uniform samples, Poisson-disk samples, or its vertices."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from .core import Mesh, vertex_normals
from .pointcloud import PointCloud

METHODS = ("uniform", "poisson", "vertices")
#: Poisson-disk samples are drawn from a seeded uniform pool this many times larger (MeshLab's
#: Monte Carlo rate is 20; 10 makes the pair search four times cheaper)
POISSON_POOL = 10
#: maximal Poisson-disk sets of radius r on area A hold about this times A / r^2 points (random
#: sequential packing of disks of radius r/2 jams near 55% coverage); the first radius guess
POISSON_DENSITY = 0.7


def sample_points(mesh: Mesh | PointCloud, n: int | None = None, seed: int = 0,
                  method: str = "uniform") -> PointCloud:
    """A point cloud of ``n`` points on the surface of ``mesh``, seeded and reproducible.

    Parameters
    ----------
    mesh : Mesh or PointCloud
        Polygons are fan-triangulated. A point cloud has no surface to sample: it gives a seeded
        random subset of ``n`` of its points (all of them for ``n=None`` or ``n`` at least its
        size) for ``uniform`` and ``vertices``; ``poisson`` needs a mesh.
    n : int, optional
        Number of points; required for ``uniform`` and ``poisson`` on a mesh (``method="vertices"``:
        None keeps every vertex a face uses; a number up to that keeps a seeded random subset of them).
    seed : int, default 0
        Seed of the random generator (``numpy.random.default_rng``): one seed, one sample.
    method : {"uniform", "poisson", "vertices"}, default "uniform"
        ``uniform``: triangles drawn with probability proportional to their area, points uniform
        in each [1]_ (so every patch of surface gets points in proportion to its area), normals the
        triangles' own. ``poisson``: Poisson-disk samples (no two closer than a radius), MeshLab's
        algorithm [2]_ (Corsini, Cignoni, Scopigno 2012: dart throwing over a uniform Monte Carlo pool
        :data:`POISSON_POOL` times larger) with the pool and the throwing order seeded, the radius
        searched until at least ``n`` samples are kept, the surplus (under 1%) dropped at random.
        MeshLab's own filter (pymeshlab ``generate_sampling_poisson_disk``) is not used: it draws
        from an unseeded generator (two runs on one pool at one radius kept 1760 points each, at
        different places), so its samples cannot be reproduced. ``vertices``: the mesh's
        own vertices without the connectivity, area-weighted vertex normals.

    Returns
    -------
    PointCloud
        Of a mesh: named ``"<mesh name> (<n> <method> samples)"`` (``"(<n> vertices)"``), with
        normals. Of a point cloud: the subset keeps the cloud's name and normals (the cloud itself
        when every point is kept).

    Raises
    ------
    SpecdescError
        An unknown method; an ``n`` that is not a positive integer, missing (``uniform``,
        ``poisson`` on a mesh) or above the number of used vertices (``vertices``); ``poisson``
        on a point cloud; a mesh of zero area (``uniform``, ``poisson``), or one on which no
        radius gives ``n`` Poisson-disk samples.

    References
    ----------
    .. [1] R. Osada, T. Funkhouser, B. Chazelle and D. Dobkin, "Shape distributions", ACM
       Transactions on Graphics 21(4), 2002 (the uniform point in a triangle from two random numbers).
    .. [2] M. Corsini, P. Cignoni and R. Scopigno, "Efficient and flexible sampling with blue noise
       properties of triangular meshes", IEEE Transactions on Visualization and Computer Graphics
       18(6), 2012.

    Examples
    --------
    >>> from specdesc import sample_points
    >>> from specdesc.mesh.shapes import icosphere
    >>> sphere = icosphere(1)
    >>> cloud = sample_points(sphere, 200, seed=0)
    >>> cloud
    PointCloud(n_points=200, with normals, name='icosphere1 (200 uniform samples)')
    >>> bool((abs((cloud.points ** 2).sum(axis=1) - 1) < 0.2).all())  # on the (inscribed) sphere
    True
    >>> sample_points(sphere, 200, seed=0) == cloud, sample_points(sphere, 200, seed=1) == cloud
    (True, False)
    >>> sample_points(sphere, 50, method="poisson").n_points
    50
    >>> sample_points(sphere, method="vertices")
    PointCloud(n_points=42, with normals, name='icosphere1 (42 vertices)')
    >>> sample_points(cloud, 20, seed=0).n_points  # a point cloud: a random subset of its points
    20
    """
    if method not in METHODS:
        raise SpecdescError(f"unknown sampling method {method!r}; choose one of {', '.join(METHODS)}", mesh.name)
    if n is not None and (isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1):
        raise SpecdescError(f"the number of points must be a positive integer, got {n!r}", mesh.name)
    rng = np.random.default_rng(seed)
    if isinstance(mesh, PointCloud):
        return subsample(mesh, n, rng, method)
    if method == "vertices":
        out = _vertices(mesh, n, rng)
    elif n is None:
        raise SpecdescError(f"sampling method {method!r} needs the number of points n", mesh.name)
    elif method == "uniform":
        p, nr = _uniform(mesh, int(n), rng)
        out = PointCloud._from_arrays(p, nr, mesh.name)
    else:
        out = _poisson(mesh, int(n), rng)
    # named for what it is, so that an error about the cloud does not seem to be about the mesh file
    what = "vertices" if method == "vertices" else f"{method} samples"
    return out.renamed(f"{mesh.name or 'mesh'} ({out.n_points} {what})")


def subsample(cloud: PointCloud, n: int | None, rng: np.random.Generator, method: str = "uniform") -> PointCloud:
    """A seeded random subset of ``n`` points of ``cloud`` (itself when ``n`` is None or not below
    its size), for :func:`sample_points` of a point cloud."""
    if method == "poisson":
        raise SpecdescError("Poisson-disk sampling needs a mesh's surface; a point cloud takes method='uniform' "
                            "(a random subset of its points)", cloud.name)
    if n is None or n >= cloud.n_points:
        return cloud
    return cloud.select(np.sort(rng.choice(cloud.n_points, size=int(n), replace=False)))


def _triangles(mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """(corners (n_tris, 3, 3), areas) of the triangulation, refusing a mesh without area."""
    t = mesh.triangles
    corners = mesh.verts[t]
    area = mesh.triangle_areas()
    total = float(area.sum())
    if not total > 0:
        raise SpecdescError("cannot sample points on a mesh of zero area", mesh.name)
    return corners, area / total


def _uniform(mesh: Mesh, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    corners, prob = _triangles(mesh)
    tri = rng.choice(len(prob), size=n, p=prob)
    r1, r2 = rng.random(n), rng.random(n)
    s = np.sqrt(r1)  # uniform in the triangle: (1 - s, s (1 - r2), s r2)
    a, b, c = corners[tri, 0], corners[tri, 1], corners[tri, 2]
    pts = (1 - s)[:, None] * a + (s * (1 - r2))[:, None] * b + (s * r2)[:, None] * c
    nr = np.cross(b - a, c - a)
    nr /= np.maximum(np.linalg.norm(nr, axis=1), 1e-300)[:, None]
    return pts, nr


def _vertices(mesh: Mesh, n: int | None, rng: np.random.Generator) -> PointCloud:
    used = np.flatnonzero(mesh.referenced())
    if n is not None:
        if n > len(used):
            raise SpecdescError(f"asked for {n} of the mesh's vertices, it has {len(used)} (n=None keeps them all)",
                                mesh.name)
        used = np.sort(rng.choice(used, size=n, replace=False))
    return PointCloud._from_arrays(mesh.verts[used], vertex_normals(mesh)[used], mesh.name)


def _poisson(mesh: Mesh, n: int, rng: np.random.Generator) -> PointCloud:
    pool, pool_normals = _uniform(mesh, POISSON_POOL * n, rng)
    priority = rng.permutation(len(pool))
    r0 = float(np.sqrt(POISSON_DENSITY * mesh.area / n))
    # every pair closer than the largest radius tried, once; smaller radii filter it
    from scipy.spatial import cKDTree

    pairs = cKDTree(pool).query_pairs(1.25 * r0, output_type="ndarray")
    dist = np.linalg.norm(pool[pairs[:, 0]] - pool[pairs[:, 1]], axis=1)
    radius, best = r0, None
    for _ in range(8):  # the count goes as 1 / r^2: a few secant steps reach it
        got = dart_throwing(len(pool), pairs[dist < radius], priority)
        if len(got) >= n and (best is None or len(got) < len(best)):
            best = got
        if n <= len(got) <= 1.01 * n + 1:
            break
        radius = min(radius * np.sqrt(len(got) / n) * (0.995 if len(got) < n else 1.0), 1.25 * r0)
    if best is None:
        raise SpecdescError(f"Poisson-disk sampling found fewer than {n} points on the surface", mesh.name)
    keep = np.sort(rng.choice(best, size=n, replace=False))
    return PointCloud._from_arrays(pool[keep], pool_normals[keep], mesh.name)


def dart_throwing(n: int, pairs: np.ndarray, priority: np.ndarray) -> np.ndarray:
    """Indices of the points that dart throwing in ``priority`` order keeps (highest first): a point
    is kept unless a kept point is among its ``pairs`` neighbours.

    This is the greedy maximal independent set of the pair graph; it is computed in parallel
    rounds (a point whose priority beats every undecided neighbour's is kept, its neighbours
    dropped), which give exactly the sequential result.
    """
    import scipy.sparse as sp

    g = sp.coo_matrix((np.ones(len(pairs), dtype=np.int8), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    g = (g + g.T).tocsr()
    indptr, nbr = g.indptr, g.indices
    has = np.diff(indptr) > 0
    starts = indptr[:-1][has]
    undecided = np.ones(n, dtype=bool)
    kept = np.zeros(n, dtype=bool)
    while undecided.any():
        vals = np.where(undecided[nbr], priority[nbr], -1)
        best = np.full(n, -1, dtype=np.int64)
        if len(vals):
            best[has] = np.maximum.reduceat(vals, starts)
        win = undecided & (priority > best)
        kept |= win
        undecided &= ~win
        lost = np.repeat(win, np.diff(indptr))  # every neighbour of a new winner is out
        undecided[nbr[lost]] = False
    return np.flatnonzero(kept)
