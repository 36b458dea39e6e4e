"""The solid inside a surface as a cut lattice of tetrahedra: a mesher that needs no clean input.

TetGen needs a closed surface that does not intersect itself, and 73 of TOSCA's 76 shapes are not
(59 have holes, 8 intersect themselves, others crash it); fTetWild repairs anything but took 99-793 s
per TOSCA shape. This mesher asks only that the surface say, everywhere, what is inside:

1. **Inside, by the generalized winding number** (Jacobson, Kavan and Sorkine-Hornung 2013): at every
   point of a regular lattice of spacing ``s``, libigl's fast winding number, which is near 1 inside
   and near 0 outside even across holes and where the surface intersects itself. The field is the
   signed distance to the surface with that sign (positive inside, clipped at ``2 s``), so that its
   zero set is the surface itself where the surface is closed, and a cap across each hole.
2. **A lattice of congruent tetrahedra**: every cube of the lattice split into Kuhn's (Freudenthal's)
   six tetrahedra around its main diagonal, which match across shared faces. Their dihedral angles are
   45, 60 and 90 degrees.
3. **Snapping** (as Labelle and Shewchuk's isosurface stuffing, 2007): a lattice vertex closer than
   ``snap`` of an edge to where that edge crosses the surface moves onto the crossing, so that no
   element is cut into a sliver. A move that would flatten or invert an element is undone.
4. **Cutting** the tetrahedra that the surface crosses along the field's linear interpolation: the
   inside part of each is a tetrahedron, a pyramid or a prism, split into tetrahedra so that every
   quadrilateral face is cut along the diagonal through its lowest-numbered vertex, which both
   elements sharing the face agree on (Dompierre, Labbe, Vallet and Camarero 1999).

The boundary of the result is the surface to second order in ``s`` where the surface is smooth and
closed; parts thinner than about ``s`` are lost or joined, so ``s`` is the resolution of the solid.
Connected pieces smaller than :data:`FRAGMENT` of the largest (lattice crumbs of a part thinner than
``s``) are dropped.
"""

from __future__ import annotations

import itertools
import logging

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from ..errors import SpecdescError
from .core import unique_rows
from .tetmesh import signed_volumes

log = logging.getLogger(__name__)

#: default snapping threshold, as a fraction of a lattice edge (isosurface stuffing's alpha)
SNAP = 0.25
#: pieces of the solid with less than this share of the largest piece's volume are dropped
FRAGMENT = 1e-3
#: the lattice may have at most this many points (about 24 bytes of work each, times a few)
MAX_POINTS = 40_000_000
#: an element whose volume is at most this times s^3 counts as flat (a snap that flattens it is undone)
FLAT = 1e-9


def _kuhn() -> np.ndarray:
    """(6, 4) corner numbers (x + 2y + 4z) of Kuhn's six tetrahedra of the unit cube, each positive."""
    corners = np.array([[(c >> 0) & 1, (c >> 1) & 1, (c >> 2) & 1] for c in range(8)], dtype=float)
    tets = []
    for a, b, _ in itertools.permutations(range(3)):
        t = [0, 1 << a, (1 << a) | (1 << b), 7]
        if signed_volumes(corners, np.array([t]))[0] < 0:
            t[1], t[2] = t[2], t[1]
        tets.append(t)
    return np.array(tets)


KUHN = _kuhn()


def _inside_field(V: np.ndarray, F: np.ndarray, P: np.ndarray, s: float) -> np.ndarray:
    """At each point of ``P``: the distance to the surface (V, F), positive where its winding number is
    above 1/2, clipped to ``[-2 s, 2 s]``."""
    import igl

    P = np.ascontiguousarray(P, dtype=np.float64)
    S, _, _, _ = igl.signed_distance(P, V, F, sign_type=igl.SIGNED_DISTANCE_TYPE_FAST_WINDING_NUMBER,
                                     lower_bound=-2.0 * s, upper_bound=2.0 * s)
    out = -np.asarray(S, dtype=np.float64)
    far = ~np.isfinite(out)  # beyond the bounds libigl gives no value: only the side is needed there
    if far.any():
        out[far] = np.where(igl.fast_winding_number(V, F, P[far]) > 0.5, 2.0 * s, -2.0 * s)
    return np.clip(out, -2.0 * s, 2.0 * s)


def lattice_tetrahedralize(V, F, spacing: float, *, snap: float = SNAP, source: str | None = None):
    """Tetrahedra filling the inside of the triangle surface (V, F), on a cut lattice of ``spacing``.

    Parameters
    ----------
    V : (n, 3) float array
    F : (m, 3) int array
        The surface. It need not be closed, manifold or free of self-intersections: inside is where its
        generalized winding number exceeds 1/2.
    spacing : float
        The lattice's spacing ``s`` (the edge of its cubes): the solid's resolution.
    snap : float, default :data:`SNAP`
        Lattice vertices within this fraction of an edge of the surface move onto it (0: none).
    source : str, optional
        Named in errors.

    Returns
    -------
    verts : (p, 3) float array
    tets : (q, 4) int array, every tetrahedron positively oriented

    Raises
    ------
    SpecdescError
        The lattice would hold more than :data:`MAX_POINTS` points (a larger spacing is needed), or no
        lattice point lies inside the surface (it encloses nothing at this spacing).

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> sphere = icosphere(3)
    >>> v, t = lattice_tetrahedralize(sphere.verts, sphere.triangles, 0.2)
    >>> len(t) > 1000, round(float(signed_volumes(v, t).sum()), 2)  # the polyhedron: 4.15
    (True, 4.06)
    """
    V = np.ascontiguousarray(V, dtype=np.float64)
    F = np.ascontiguousarray(F, dtype=np.int64)
    s = float(spacing)
    if not (s > 0 and np.isfinite(s)):
        raise SpecdescError(f"the lattice spacing must be positive, got {spacing}", source)
    if not 0 <= snap < 0.5:
        raise SpecdescError(f"snap must be in [0, 0.5), got {snap}", source)
    if _enclosed_volume(V, F) < 0:  # oriented inward: the winding number is -1 inside, so turn it outward
        log.info("%s: the surface is oriented inward; the lattice mesher turns it outward", source or "mesh")
        F = F[:, ::-1].copy()
    lo = V.min(axis=0) - 1.5 * s
    n = np.ceil((V.max(axis=0) + 1.5 * s - lo) / s).astype(np.int64) + 1
    if int(np.prod(n)) > MAX_POINTS:
        raise SpecdescError(f"a lattice of spacing {s:.4g} would hold {int(np.prod(n)):,} points (at most "
                            f"{MAX_POINTS:,}); use a larger edge_length", source)
    # lattice point (i, j, k) is number i + nx (j + ny k)
    gx, gy, gz = (lo[a] + s * np.arange(n[a]) for a in range(3))
    P = np.stack(np.meshgrid(gx, gy, gz, indexing="ij"), axis=-1).reshape(-1, 3, order="F")
    f = _inside_field(V, F, P, s)
    nothing = SpecdescError(f"no point of a lattice of spacing {s:.4g} lies inside the surface (a smaller "
                            "edge_length resolves thinner solids)", source)
    if not (f > 0).any():
        raise nothing
    verts, tets = _cut(P, f, _lattice_tets(n, f), s, snap)
    if len(tets) == 0:  # the few inside points snapped onto the surface: nothing is left at this spacing
        raise nothing
    return _drop_fragments(verts, tets)


def _enclosed_volume(V, F) -> float:
    """The signed volume the triangles enclose (negative when they face inward; approximate with holes)."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def _lattice_tets(n: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Kuhn tetrahedra (lattice point numbers) of every cube with a corner inside, whose own corners
    are not all outside."""
    nx, ny, nz = (int(x) for x in n)
    ijk = np.stack(np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), np.arange(nz - 1), indexing="ij"), -1)
    base = (ijk[..., 0] + nx * (ijk[..., 1] + ny * ijk[..., 2])).reshape(-1)
    offset = np.array([(c & 1) + nx * (((c >> 1) & 1) + ny * ((c >> 2) & 1)) for c in range(8)])
    corners = base[:, None] + offset[None, :]  # (cubes, 8)
    corners = corners[(f[corners] > 0).any(axis=1)]
    tets = corners[:, KUHN].reshape(-1, 4)
    return tets[(f[tets] > 0).any(axis=1)]


def _tet_edges(tets: np.ndarray) -> np.ndarray:
    """The six edges of every tetrahedron, each as (low, high) vertex numbers."""
    return np.sort(tets[:, _EDGE_PAIRS].reshape(-1, 2), axis=1)


_EDGE_PAIRS = np.array([[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]])


def _snaps(P, f, tets, snap):
    """The lattice vertices that may snap, and the crossing each would move to: the nearest crossing on
    its edges that lies within ``snap`` of an edge from it."""
    edges = unique_rows(_tet_edges(tets), len(P))
    a, b = edges[:, 0], edges[:, 1]
    crossing = (f[a] > 0) != (f[b] > 0)
    a, b = a[crossing], b[crossing]
    t = f[a] / (f[a] - f[b])  # from a
    point = P[a] + t[:, None] * (P[b] - P[a])
    length = np.linalg.norm(P[b] - P[a], axis=1)
    v = np.concatenate([a, b])
    frac = np.concatenate([t, 1.0 - t])
    dist = frac * np.concatenate([length, length])
    point = np.concatenate([point, point])
    ok = frac < snap
    v, dist, point = v[ok], dist[ok], point[ok]
    order = np.lexsort((dist, v))
    v, point = v[order], point[order]
    first = np.ones(len(v), dtype=bool)
    first[1:] = v[1:] != v[:-1]
    return v[first], point[first]


def _cut(P, f, tets, s, snap):
    """Snap, cut and split; undo the snaps that flatten or invert an element."""
    snap_v, snap_to = _snaps(P, f, tets, snap) if snap > 0 else (np.zeros(0, np.int64), np.zeros((0, 3)))
    allowed = np.ones(len(snap_v), dtype=bool)
    while True:
        g = f.copy()
        g[snap_v[allowed]] = 0.0
        pos = P.copy()
        pos[snap_v[allowed]] = snap_to[allowed]
        out, cut_a, cut_b = _pieces(g, tets, len(P))
        t = (f[cut_a] / (f[cut_a] - f[cut_b]))[:, None]
        cuts = P[cut_a] + t * (P[cut_b] - P[cut_a])
        ref = np.concatenate([P, cuts])  # unsnapped: every piece is a proper part of its lattice element
        flip = signed_volumes(ref, out) < 0
        out[flip, 1], out[flip, 2] = out[flip, 2], out[flip, 1].copy()
        verts = np.concatenate([pos, cuts])
        bad = signed_volumes(verts, out) <= FLAT * s**3
        if not bad.any():
            return verts, out
        culprits = np.intersect1d(out[bad].ravel(), snap_v[allowed])
        if len(culprits) == 0:  # flat with no snap (a crossing at an edge's very end): drop those elements
            return verts, out[~bad]
        allowed &= ~np.isin(snap_v, culprits)


def _pieces(g, tets, N):
    """The inside part of every lattice tetrahedron, split into tetrahedra (unoriented).

    ``g``'s sign says inside (+), on the surface (0, a snapped vertex) or outside (-). Crossing points
    are numbered ``N + i`` for the i-th of ``(cut_a[i], cut_b[i])`` (inside, outside end), so that every
    quadrilateral can be split through its lowest-numbered vertex.

    Returns
    -------
    out : (q, 4) int array
    cut_a, cut_b : (c,) int arrays
    """
    sign = np.sign(g[tets]).astype(np.int64)
    order = np.argsort(-sign, axis=1, kind="stable")
    w = np.take_along_axis(tets, order, axis=1)  # inside vertices first, then on, then outside
    sg = np.take_along_axis(sign, order, axis=1)
    n_in = (sg > 0).sum(axis=1)
    n_out = (sg < 0).sum(axis=1)
    # every (inside, outside) pair of a cut tetrahedron: the crossings
    pairs = [np.stack([w[:, i], w[:, j]], 1)[(sg[:, i] > 0) & (sg[:, j] < 0)] for i in range(4) for j in range(4)
             if i < j]
    keys_all = np.concatenate([p[:, 0] * N + p[:, 1] for p in pairs]) if pairs else np.zeros(0, np.int64)
    keys = np.unique(keys_all)
    cut_a, cut_b = keys // N, keys % N

    def cut(p, q):
        return N + np.searchsorted(keys, p * N + q)

    out = []
    whole = (n_in > 0) & (n_out == 0)
    out.append(tets[whole])
    one = (n_in == 1) & (n_out > 0)
    if one.any():
        x = w[one].copy()
        for j in (1, 2, 3):
            o = sg[one][:, j] < 0
            x[o, j] = cut(x[o, 0], x[o, j])
        out.append(x)
    pyr = (n_in == 2) & (n_out == 1) & (sg[:, 2] == 0)
    if pyr.any():
        p1, p2, z, q = w[pyr].T
        out.extend(_pyramid(z, np.stack([p1, p2, cut(p2, q), cut(p1, q)], 1)))
    two = (n_in == 2) & (n_out == 2)
    if two.any():
        p1, p2, q1, q2 = w[two].T
        out.extend(_prism(np.stack([p1, cut(p1, q1), cut(p1, q2), p2, cut(p2, q1), cut(p2, q2)], 1)))
    three = (n_in == 3) & (n_out == 1)
    if three.any():
        p1, p2, p3, q = w[three].T
        out.extend(_prism(np.stack([p1, p2, p3, cut(p1, q), cut(p2, q), cut(p3, q)], 1)))
    return np.concatenate(out).astype(np.int64), cut_a, cut_b


def _pyramid(apex, quad):
    """Two tetrahedra of each pyramid: the apex over its quad ``(q0, q1, q2, q3)`` (cyclic), split along
    the diagonal through the quad's lowest-numbered vertex."""
    q0, q1, q2, q3 = quad.T
    even = np.isin(quad.argmin(axis=1), (0, 2))  # diagonal q0-q2
    first = np.where(even[:, None], np.stack([apex, q0, q1, q2], 1), np.stack([apex, q0, q1, q3], 1))
    second = np.where(even[:, None], np.stack([apex, q0, q2, q3], 1), np.stack([apex, q1, q2, q3], 1))
    return [first, second]


def _prism(Q):
    """Three tetrahedra of each prism ``(a0, a1, a2, b0, b1, b2)`` (``a_i b_i`` its vertical edges), every
    quad split along the diagonal through its lowest-numbered vertex."""
    x = Q.argmin(axis=1)
    swap = x >= 3
    Q = np.where(swap[:, None], np.concatenate([Q[:, 3:], Q[:, :3]], 1), Q)
    x = np.where(swap, x - 3, x)
    r = (x[:, None] + np.arange(3)[None, :]) % 3
    a = np.take_along_axis(Q[:, :3], r, axis=1)
    b = np.take_along_axis(Q[:, 3:], r, axis=1)
    a0, a1, a2 = a.T
    b0, b1, b2 = b.T
    lead = np.minimum(a1, b2) < np.minimum(a2, b1)  # diagonal a1-b2 of the quad (a1, a2, b2, b1)
    first = np.stack([a0, b0, b1, b2], 1)
    second = np.where(lead[:, None], np.stack([a0, a1, a2, b2], 1), np.stack([a0, a1, a2, b1], 1))
    third = np.where(lead[:, None], np.stack([a0, a1, b2, b1], 1), np.stack([a0, a2, b2, b1], 1))
    return [first, second, third]


def solid_pieces(tets: np.ndarray, n_verts: int) -> tuple[int, np.ndarray]:
    """The connected pieces of a solid: tetrahedra that share a vertex are in one piece.

    Parameters
    ----------
    tets : (m, 4) int array
    n_verts : int

    Returns
    -------
    count : int
    labels : (m,) int array
        Each tetrahedron's piece.

    Examples
    --------
    >>> import numpy as np
    >>> solid_pieces(np.array([[0, 1, 2, 3], [3, 4, 5, 6], [7, 8, 9, 10]]), 11)[0]  # two touch at vertex 3
    2
    """
    m = len(tets)
    inc = sp.csr_matrix((np.ones(4 * m), (np.repeat(np.arange(m), 4), np.asarray(tets).ravel())), shape=(m, n_verts))
    c, labels = connected_components(inc @ inc.T, directed=False)
    return int(c), labels


def _drop_fragments(verts, tets):
    """Keep the pieces of at least :data:`FRAGMENT` of the largest one's volume; drop unused vertices."""
    used, inv = np.unique(tets, return_inverse=True)
    tets = inv.reshape(tets.shape)
    verts = verts[used]
    c, label = solid_pieces(tets, len(verts))
    if c > 1:
        vol = np.bincount(label, weights=signed_volumes(verts, tets), minlength=c)
        keep = vol[label] >= FRAGMENT * vol.max()
        tets = tets[keep]
        used, inv = np.unique(tets, return_inverse=True)
        tets, verts = inv.reshape(tets.shape), verts[used]
    return verts, tets
