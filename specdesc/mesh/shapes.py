"""Generated meshes with known geometry: spheres, tori (triangles or quads), and helpers.

Used by the tests (analytic spectra), the demo job and the synthetic dataset. Everything is
deterministic.
"""

from __future__ import annotations

import numpy as np

from .core import Mesh


def icosphere(subdivisions: int = 3, radius: float = 1.0) -> Mesh:
    """A geodesic sphere: the icosahedron, midpoint-subdivided ``subdivisions`` times, on the sphere.

    Vertex counts: 10 * 4**s + 2 (s = 4: 2,562; 5: 10,242; 6: 40,962; 7: 163,842).
    """
    p = (1.0 + 5.0**0.5) / 2.0
    v = np.array(
        [[-1, p, 0], [1, p, 0], [-1, -p, 0], [1, -p, 0], [0, -1, p], [0, 1, p],
         [0, -1, -p], [0, 1, -p], [p, 0, -1], [p, 0, 1], [-p, 0, -1], [-p, 0, 1]],
        dtype=np.float64,
    )
    f = np.array(
        [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]],
        dtype=np.int64,
    )
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    for _ in range(subdivisions):
        v, f = _midpoint_subdivide(v, f)
        v /= np.linalg.norm(v, axis=1, keepdims=True)
    return Mesh(v * radius, f, name=f"icosphere{subdivisions}")


def _midpoint_subdivide(v: np.ndarray, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    e.sort(axis=1)
    uniq, inv = np.unique(e, axis=0, return_inverse=True)
    inv = inv.reshape(3, -1).T + len(v)  # midpoint index of edges (01, 12, 20) per face
    mid = 0.5 * (v[uniq[:, 0]] + v[uniq[:, 1]])
    a, b, c = f[:, 0], f[:, 1], f[:, 2]
    ab, bc, ca = inv[:, 0], inv[:, 1], inv[:, 2]
    nf = np.concatenate(
        [np.stack([a, ab, ca], 1), np.stack([b, bc, ab], 1), np.stack([c, ca, bc], 1), np.stack([ab, bc, ca], 1)]
    )
    return np.vstack([v, mid]), nf


def torus_grid(n_u: int = 32, n_v: int = 16, R: float = 1.0, r: float = 0.35) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and (n_u * n_v, 4) quads of a torus grid (quad i, i+1 along u and v, wrapped)."""
    u = np.arange(n_u) * (2 * np.pi / n_u)
    w = np.arange(n_v) * (2 * np.pi / n_v)
    uu, ww = np.meshgrid(u, w, indexing="ij")
    verts = np.stack(
        [(R + r * np.cos(ww)) * np.cos(uu), (R + r * np.cos(ww)) * np.sin(uu), r * np.sin(ww)], axis=-1
    ).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n_u), np.arange(n_v), indexing="ij")
    idx = lambda a, b: (a % n_u) * n_v + (b % n_v)  # noqa: E731
    quads = np.stack([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)], axis=-1).reshape(-1, 4)
    return verts, quads


def torus(n_u: int = 32, n_v: int = 16, R: float = 1.0, r: float = 0.35, quads: bool = False) -> Mesh:
    """A torus, as quads or as triangles (each quad split along its 0-2 diagonal)."""
    v, q = torus_grid(n_u, n_v, R, r)
    if quads:
        return Mesh(v, q, name=f"torus_quad{n_u}x{n_v}")
    t = np.concatenate([q[:, [0, 1, 2]], q[:, [0, 2, 3]]])
    return Mesh(v, t, name=f"torus{n_u}x{n_v}")


def disjoint_union(*meshes: Mesh, offsets=None) -> Mesh:
    """One mesh holding copies of ``meshes``, each translated by its row of ``offsets`` (3-vectors)."""
    if offsets is None:
        offsets = [(3.0 * i, 0.0, 0.0) for i in range(len(meshes))]
    verts, polys, base = [], [], 0
    for m, off in zip(meshes, offsets):
        verts.append(m.verts + np.asarray(off, dtype=np.float64))
        polys.extend(np.asarray(p) + base for p in (m.faces if not isinstance(m.faces, np.ndarray) else list(m.faces)))
        base += m.n_verts
    return Mesh(np.vstack(verts), polys, name="+".join(m.name or "mesh" for m in meshes))


def blob(subdivisions: int = 3, seed: int = 0, amplitude: float = 0.25, n_waves: int = 6) -> Mesh:
    """A closed, asymmetric, smooth shape: an icosphere with random low-frequency radial bumps.

    The radius at unit direction ``u`` is ``1 + amplitude * mean_j sin(k_j . u + phase_j)`` with
    ``n_waves`` random wave vectors drawn from ``seed``; no two seeds give the same shape, and no
    symmetry makes eigenvalues repeat.
    """
    base = icosphere(subdivisions)
    rng = np.random.default_rng(seed)
    k = rng.normal(size=(n_waves, 3)) * 1.5
    ph = rng.uniform(0, 2 * np.pi, n_waves)
    u = base.verts
    r = 1.0 + amplitude * np.sin(u @ k.T + ph).mean(axis=1)
    return Mesh(u * r[:, None], base.faces, name=f"blob{subdivisions}-{seed}")
