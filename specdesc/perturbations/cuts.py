"""Transformations that cut the surface (SHREC'10): geodesic holes, single-face micro-holes, and a
part cut away by a plane. Each removes faces, drops the vertices no face uses any more, and checks
what it promises (the count and area of what it removed, the components it kept)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh, edge_use
from ..mesh.geodesic import edge_length_graph, geodesic_distances
from .base import Strength, at_strength, register_perturbation
from .edit import drop_unreferenced, largest_piece, triangle_mesh, vertex_areas

#: strength 1..5 -> the number of holes
HOLE_COUNTS = (1, 2, 4, 6, 8)
#: strength 1..5 -> the fraction of the faces removed as micro-holes
MICROHOLE_FRACTIONS = (0.005, 0.01, 0.02, 0.04, 0.06)
#: strength 1..5 -> the fraction of the surface area a plane cuts away
PARTIAL_FRACTIONS = (0.05, 0.10, 0.20, 0.30, 0.40)


def _euler(tris: np.ndarray) -> int:
    """V - E + F of the complex of the triangles ``tris`` (their vertices, edges and faces)."""
    if len(tris) == 0:
        return 0
    n_e = len(edge_use(tris, int(tris.max()) + 1)[2])
    return len(np.unique(tris)) - n_e + len(tris)


@register_perturbation("holes", label="holes", strengths="1, 2, 4, 6, 8 holes of 1% of the area each")
def holes(mesh: Mesh, *, strength: Strength = 3, n_holes: int | None = None, hole_area: float = 0.01,
          seed: int = 0) -> Mesh:
    """Cut ``n_holes`` geodesic disks out of the surface, each of ``hole_area`` of the total area.

    A hole is the triangles nearest to its centre along the surface (their vertices' mean distance,
    Dijkstra along the edges) up to ``hole_area`` of the total area ``A``: a geodesic disk of radius
    about ``r = sqrt(hole_area * A / pi)``. Centres are drawn at random in proportion to area and
    accepted when the hole they make is a topological disk (one connected patch with Euler
    characteristic 1: no band around a thin limb), its removal leaves the number of components
    unchanged, and it lies at least ``3 r`` along the surface from the holes already cut. The
    vertices inside are dropped.

    Parameters
    ----------
    mesh : Mesh
    strength : {1, 2, 3, 4, 5}, default 3
        1, 2, 4, 6 or 8 holes.
    n_holes : int, optional
        Replaces ``strength``'s.
    hole_area : float, default 0.01
        Each hole's area as a fraction of the total.
    seed : int

    Raises
    ------
    SpecdescError
        When fewer than ``n_holes`` disks fit (the message says how many did).
    """
    n_holes = at_strength("holes", HOLE_COUNTS, strength) if n_holes is None else int(n_holes)
    if n_holes < 1:
        raise SpecdescError(f"holes needs n_holes >= 1, got {n_holes}")
    if not 0 < hole_area * n_holes < 0.5:
        raise SpecdescError(f"holes: {n_holes} holes of {hole_area} of the area each would remove half of it or more")
    m = triangle_mesh(mesh)
    t, areas = m.triangles, m.triangle_areas()
    total = float(areas.sum())
    r = float(np.sqrt(hole_area * total / np.pi))
    G = edge_length_graph(m.verts, m.edges)
    n_comp = m.components()[0]
    rng = np.random.default_rng(seed)
    vmass = vertex_areas(t, areas, m.n_verts)
    candidates = rng.choice(m.n_verts, size=min(m.n_verts, 40 * n_holes + 200), replace=False,
                            p=vmass / vmass.sum())
    removed = np.zeros(len(t), dtype=bool)
    away = np.full(m.n_verts, np.inf)  # distance from the holes cut so far
    cut = 0
    for c in candidates:
        if away[c] < 3 * r:
            continue
        fd = geodesic_distances(G, c, limit=2 * r)[t].mean(axis=1)
        near = np.flatnonzero(np.isfinite(fd) & ~removed)
        near = near[np.argsort(fd[near], kind="stable")]
        k = int(np.searchsorted(np.cumsum(areas[near]), hole_area * total))
        if k >= len(near):  # not that much surface within 2 r
            continue
        hole = np.zeros(len(t), dtype=bool)
        hole[near[:k + 1]] = True
        if _euler(t[hole]) != 1:
            continue
        trial = removed | hole
        if drop_unreferenced(m.select_faces(~trial)).components()[0] != n_comp or not _connected(t[hole]):
            continue
        removed = trial
        away = np.minimum(away, geodesic_distances(G, c, limit=3 * r))
        cut += 1
        if cut == n_holes:
            break
    if cut < n_holes:
        raise SpecdescError(f"holes: only {cut} of {n_holes} geodesic disks of radius {r:.4g} fit ({len(candidates)} "
                            f"centres tried)", mesh.name)
    return drop_unreferenced(m.select_faces(~removed))


def _connected(tris: np.ndarray) -> bool:
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    if len(tris) == 0:
        return False
    u, inv = np.unique(tris, return_inverse=True)
    inv = inv.reshape(-1, 3)
    e = np.concatenate([inv[:, [0, 1]], inv[:, [1, 2]]])
    A = sp.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(len(u), len(u)))
    return connected_components(A, directed=False)[0] == 1


@register_perturbation("microholes", label="micro-holes", strengths="0.5%, 1%, 2%, 4%, 6% of the triangles removed")
def microholes(mesh: Mesh, *, strength: Strength = 3, fraction: float | None = None, seed: int = 0) -> Mesh:
    """Remove a random ``fraction`` of the triangles one by one, each a hole of its own: no two
    removed triangles share a vertex, none touches a boundary, so every removal opens one
    three-edge boundary loop and no vertex is lost. Vertices, components and the rest of the
    faces are unchanged.

    Parameters
    ----------
    mesh : Mesh
    strength : {1, 2, 3, 4, 5}, default 3
        0.5%, 1%, 2%, 4%, 6% of the triangles.
    fraction : float, optional
        Replaces ``strength``'s; at most about 1/6 fits (a triangle's three vertices block their
        other triangles).
    seed : int

    Raises
    ------
    SpecdescError
        When that many vertex-disjoint interior triangles cannot be found.
    """
    fraction = at_strength("microholes", MICROHOLE_FRACTIONS, strength) if fraction is None else fraction
    if not 0 < fraction < 1:
        raise SpecdescError(f"microholes fraction must be in (0, 1), got {fraction}")
    m = triangle_mesh(mesh)
    t = m.triangles
    target = max(1, int(round(fraction * len(t))))
    e, inv, counts = edge_use(t, m.n_verts)
    on_boundary = np.zeros(m.n_verts, dtype=bool)
    on_boundary[e[(counts == 1)[inv]].ravel()] = True
    blocked = on_boundary.copy()
    # a vertex with fewer than 4 triangles would become a dangling fan after its triangle goes
    blocked |= np.bincount(t.ravel(), minlength=m.n_verts) < 4
    removed = []
    for f in np.random.default_rng(seed).permutation(len(t)):
        a, b, c = t[f]
        if blocked[a] or blocked[b] or blocked[c]:
            continue
        blocked[a] = blocked[b] = blocked[c] = True
        removed.append(f)
        if len(removed) == target:
            break
    if len(removed) < target:
        raise SpecdescError(f"microholes: only {len(removed)} vertex-disjoint interior triangles found, "
                            f"{target} ({100 * fraction:g}%) asked", mesh.name)
    keep = np.ones(len(t), dtype=bool)
    keep[removed] = False
    out = m.select_faces(keep)
    if not out.referenced().all():  # cannot happen by construction; a promise, so checked
        raise SpecdescError("microholes removed a vertex", mesh.name)
    return out


@register_perturbation("partial", label="partial", strengths="5%, 10%, 20%, 30%, 40% of the area cut away")
def partial(mesh: Mesh, *, strength: Strength = 3, fraction: float | None = None, tolerance: float = 0.05,
            seed: int = 0) -> Mesh:
    """Cut away ``fraction`` of the surface area with a plane of random direction and keep the
    largest piece that remains.

    The plane's offset along its (seeded random) normal is set so that the triangles whose centroids
    lie beyond it hold ``fraction`` of the area. When the cut splits the rest so that the largest
    piece keeps less than ``1 - fraction - tolerance`` of the area, another direction is drawn (up
    to 20).

    Parameters
    ----------
    mesh : Mesh
    strength : {1, 2, 3, 4, 5}, default 3
        5%, 10%, 20%, 30%, 40% of the area cut away.
    fraction : float, optional
        Replaces ``strength``'s, in (0, 1).
    tolerance : float, default 0.05
        How much less than ``1 - fraction`` of the area the kept piece may hold.
    seed : int

    Raises
    ------
    SpecdescError
        When no direction keeps enough.
    """
    fraction = at_strength("partial", PARTIAL_FRACTIONS, strength) if fraction is None else fraction
    if not 0 < fraction < 1:
        raise SpecdescError(f"partial fraction must be in (0, 1), got {fraction}")
    m = triangle_mesh(mesh)
    t, areas = m.triangles, m.triangle_areas()
    total = float(areas.sum())
    cen = m.verts[t].mean(axis=1)
    rng = np.random.default_rng(seed)
    best = 0.0
    for _ in range(20):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        h = cen @ n
        order = np.argsort(h)
        cum = np.cumsum(areas[order])
        k = int(np.searchsorted(cum, (1 - fraction) * total))  # faces order[:k + 1] keep 1 - fraction
        keep = np.zeros(len(t), dtype=bool)
        keep[order[:k + 1]] = True
        out = largest_piece(drop_unreferenced(m.select_faces(keep)))
        kept = out.area / total
        if kept >= 1 - fraction - tolerance:
            return out
        best = max(best, kept)
    raise SpecdescError(f"partial: no plane cutting {100 * fraction:g}% of the area left a piece of at least "
                        f"{100 * (1 - fraction - tolerance):g}% (best {100 * best:.1f}%, 20 directions)", mesh.name)
