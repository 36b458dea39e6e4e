"""Welds (SHREC'10 "topology"): vertices close in space but far along the surface merged, so that
parts touch."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

from ..errors import SpecdescError
from ..mesh.core import Mesh, vertex_normals
from ..mesh.geodesic import edge_length_graph, geodesic_distances
from .base import Strength, at_strength, register_perturbation
from .edit import triangle_mesh

#: number of welds per strength
TABLE = (1, 2, 3, 4, 5)

#: vertices sampled (seeded) to look for close pairs among; the pairs found are refined on the full mesh
N_SAMPLES = 4000

#: a candidate pair's segment must leave both surfaces within 60 degrees of the normal
#: (|cos| >= 0.5): parts facing each other, not neighbours on one sheet
MIN_FACING = 0.5


@register_perturbation("topology", label="topology", strengths="1, 2, 3, 4, 5 welds of parts close in space")
def topology(mesh: Mesh, *, strength: Strength = 3, n_welds: int | None = None, max_gap: float = 0.05,
             min_ratio: float = 4.0, seed: int = 0) -> Mesh:
    """Weld ``n_welds`` pairs of vertices that are close in space but far along the surface.

    Strengths, the number of welds: 1 to 5. On TOSCA's poses qualifying pairs are few (with the
    defaults, one shape of each class, two of some: cat 1-2, centaur 1-4, david 6-8, dog 2-8, horse
    2-3, michael 5-11, victoria 9-13, wolf 1); a shape with fewer than asked fails, reported.

    A pair (u, v) qualifies when ``|u - v| <= max_gap * bbox_diagonal`` and the distance along the
    edges between them is at least ``min_ratio * |u - v|`` and at least ``0.1 * sqrt(area)``.
    Candidates are looked for among :data:`N_SAMPLES` seeded random vertices whose normals face
    each other (the segment within 60 degrees of both normals), the smallest gaps first; each one
    chosen is refined to the closest vertex pair within a sample spacing along the surface of
    either end, and checked again. The welds are spread out: each at least ``0.1 * sqrt(area)``
    along the surface from the earlier ones, and no two welds' closed 1-rings (of both ends)
    overlap; the two ends of a weld share no neighbour.

    A weld moves both vertices to their midpoint and merges them into one vertex (the lower index).
    Promised and checked: each weld lowers the vertex count by exactly 1 and the Euler
    characteristic V - E + F by exactly 1 (no edge or face merges, no face degenerates); the number
    of components can only drop. The first Betti number of the edge graph (E - V + C) grows by one
    for each weld within a component; a weld that joins two components leaves it and lowers C. The
    welded vertex is non-manifold (two fans meeting at a point), as SHREC'10's topology shapes are.

    Parameters
    ----------
    mesh : Mesh
        Triangle or polygon mesh (polygons are fan-triangulated first).
    strength : int, default 3
        1 .. 5, see above.
    n_welds : int, optional
        Overrides the table: the number of welds, >= 1.
    max_gap : float, default 0.05
        The largest distance between welded vertices, relative to the bounding-box diagonal.
    min_ratio : float, default 4.0
        The smallest ratio of distance along the surface to distance in space of a welded pair.
    seed : int
        Seeds the vertex sample (``np.random.default_rng``).

    Raises
    ------
    SpecdescError
        On a strength other than 1..5 or a parameter out of range, or when fewer than ``n_welds``
        qualifying, spread-out pairs exist (a sphere has none; the message says how many were found).
    """
    k = at_strength("topology", TABLE, strength)
    if n_welds is not None:
        if isinstance(n_welds, bool) or not isinstance(n_welds, (int, np.integer)) or n_welds < 1:
            raise SpecdescError(f"topology n_welds must be an integer >= 1, got {n_welds!r}")
        k = int(n_welds)
    if not 0 < max_gap <= 1:
        raise SpecdescError(f"topology max_gap must be in (0, 1], got {max_gap!r}")
    if not min_ratio >= 1:
        raise SpecdescError(f"topology min_ratio must be >= 1, got {min_ratio!r}")
    tri = triangle_mesh(mesh)
    pairs = _find_pairs(tri, k, max_gap * tri.bbox_diagonal, float(min_ratio), np.random.default_rng(seed))
    if len(pairs) < k:
        raise SpecdescError(f"found {len(pairs)} pairs of vertices to weld (close in space, far along the surface, "
                            f"spread out), {k} needed", mesh.name)
    out = _weld(tri, pairs)
    _check(tri, out, k, mesh.name)
    return out


def _find_pairs(tri: Mesh, k: int, gap: float, min_ratio: float, rng) -> list[tuple[int, int]]:
    v, n = tri.verts, tri.n_verts
    floor = 0.1 * np.sqrt(tri.area)
    G = edge_length_graph(v, tri.edges)
    A = tri.adjacency()
    nrm = vertex_normals(tri)
    sample = np.sort(rng.choice(n, size=min(n, N_SAMPLES), replace=False))
    ij = cKDTree(v[sample]).query_pairs(gap, output_type="ndarray")
    if len(ij) == 0:
        return []
    u, w = sample[ij[:, 0]], sample[ij[:, 1]]
    d = v[w] - v[u]
    dist = np.linalg.norm(d, axis=1)
    # outward normals face each other across empty space; the sign flips them on an inward-oriented mesh
    sign = 1.0 if np.einsum("ij,ij->", v - v.mean(axis=0), nrm) >= 0 else -1.0
    cos_u = sign * np.einsum("ij,ij->i", d, nrm[u]) / dist
    cos_w = -sign * np.einsum("ij,ij->i", d, nrm[w]) / dist
    keep = (cos_u >= MIN_FACING) & (cos_w >= MIN_FACING) & (dist > 0)
    u, w, dist = u[keep], w[keep], dist[keep]
    order = np.lexsort((rng.random(len(dist)), np.round(dist / gap, 9)))  # smallest gaps first, ties seeded
    spacing = 2.0 * np.sqrt(tri.area / len(sample))
    blocked = np.zeros(n, dtype=bool)  # within `floor` along the surface of a chosen weld
    ring_used = np.zeros(n, dtype=bool)  # in the closed 1-ring of a chosen weld's end
    chosen: list[tuple[int, int]] = []

    # a coarse graph on the sample (Voronoi cells along the edges): its distances are lengths of
    # real paths, upper bounds that reject most near pairs without a Dijkstra on the full mesh
    coarse = _coarse_graph(G, tri.edges, sample)
    slot = np.full(n, -1, dtype=np.int64)
    slot[sample] = np.arange(len(sample))
    reach = max(min_ratio * gap, floor)
    cache: dict[int, np.ndarray] = {}

    def far_apart(p: int, q: int, dpq: float) -> bool:
        need = max(min_ratio * dpq, floor)
        if slot[p] >= 0 and slot[q] >= 0:
            if p not in cache:
                cache[p] = dijkstra(coarse, directed=False, indices=int(slot[p]), limit=reach)
            if cache[p][slot[q]] < need:
                return False
        return bool(geodesic_distances(G, p, limit=need)[q] >= need)

    def ring(p: int) -> np.ndarray:
        return np.append(A.indices[A.indptr[p]:A.indptr[p + 1]], p)

    for i in order.tolist():
        p, q = int(u[i]), int(w[i])
        if blocked[p] or blocked[q]:
            continue
        if not far_apart(p, q, float(dist[i])):
            continue
        # refine: the closest pair among the vertices within a sample spacing of either end
        near_p = np.flatnonzero(geodesic_distances(G, p, limit=spacing) <= spacing)
        near_q = np.flatnonzero(geodesic_distances(G, q, limit=spacing) <= spacing)
        dq, jq = cKDTree(v[near_q]).query(v[near_p])
        j = int(np.flatnonzero(dq <= dq.min() * (1 + 1e-9))[0])
        p2, q2, d2 = int(near_p[j]), int(near_q[jq[j]]), float(dq[j])
        if (p2, q2) != (p, q) and d2 > 0 and not blocked[p2] and not blocked[q2] and far_apart(p2, q2, d2):
            p, q = p2, q2
        rp, rq = ring(p), ring(q)
        if np.intersect1d(rp, rq).size or ring_used[rp].any() or ring_used[rq].any():
            continue
        chosen.append((min(p, q), max(p, q)))
        ring_used[rp] = ring_used[rq] = True
        blocked |= geodesic_distances(G, [p, q], limit=floor) < floor
        if len(chosen) == k:
            break
    return chosen


def _coarse_graph(G, edges: np.ndarray, sample: np.ndarray):
    """The graph on ``sample`` joining the nearest samples (along ``G``) of the ends of every edge
    whose ends have different nearest samples, weighted by the shortest such path."""
    d, _, src = dijkstra(G, directed=False, indices=sample, min_only=True, return_predecessors=True)
    slot = np.full(G.shape[0], -1, dtype=np.int64)
    slot[sample] = np.arange(len(sample))
    a, b = edges[:, 0], edges[:, 1]
    sa, sb = src[a], src[b]
    m = (sa >= 0) & (sb >= 0) & (sa != sb)
    a, b, sa, sb = a[m], b[m], slot[sa[m]], slot[sb[m]]
    w = d[a] + np.asarray(G[a, b]).ravel() + d[b]
    lo, hi = np.minimum(sa, sb), np.maximum(sa, sb)
    order = np.lexsort((w, hi, lo))  # the lightest first within each pair
    key = lo[order] * len(sample) + hi[order]
    first = order[np.r_[True, key[1:] != key[:-1]]]
    k = len(sample)
    C = sp.coo_matrix((w[first], (lo[first], hi[first])), shape=(k, k)).tocsr()
    return C + C.T


def _weld(tri: Mesh, pairs: list[tuple[int, int]]) -> Mesh:
    v = np.array(tri.verts)
    remap = np.arange(tri.n_verts)
    for p, q in pairs:
        v[p] = 0.5 * (v[p] + v[q])
        remap[q] = p
    t = remap[tri.triangles]
    good = (t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 2] != t[:, 0])
    t = t[good]
    merged = Mesh._from_csr(v, t.ravel(), np.arange(0, 3 * len(t) + 1, 3), tri.name)
    keep = np.ones(tri.n_verts, dtype=bool)
    keep[[q for _, q in pairs]] = False  # the merged-away ends; vertices unreferenced before stay
    return merged.submesh_vertices(keep)[0]


def _euler(m: Mesh) -> int:
    return m.n_verts - len(m.edges) + m.n_faces


def _check(tri: Mesh, out: Mesh, k: int, name: str | None) -> None:
    if out.n_verts != tri.n_verts - k:
        raise SpecdescError(f"{k} welds changed the vertex count by {out.n_verts - tri.n_verts}", name)
    dchi = _euler(out) - _euler(tri)
    if dchi != -k:
        raise SpecdescError(f"{k} welds changed the Euler characteristic by {dchi}", name)
    if out.components()[0] > tri.components()[0]:
        raise SpecdescError("welding split the mesh", name)

