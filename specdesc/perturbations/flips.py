"""Edge flips (SHREC'10 "triangulation"): the same vertices, connected differently."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh, edge_use
from .base import Strength, at_strength, register_perturbation
from .edit import triangle_mesh

#: fraction of the edges flipped per strength
TABLE = (0.025, 0.05, 0.10, 0.15, 0.20)


@register_perturbation("flips", label="flips", strengths="2.5%, 5%, 10%, 15%, 20% of the edges flipped")
def flips(mesh: Mesh, *, strength: Strength = 3, fraction: float | None = None, seed: int = 0) -> Mesh:
    """Flip ``round(fraction * n_edges)`` random interior edges, each independently of the others.

    Strengths, the fraction of the edges flipped: 1: 2.5%, 2: 5%, 3: 10%, 4: 15%, 5: 20%.

    Edge (a, b) between triangles (a, b, c) and (b, a, d) becomes (c, d), the new triangles
    (a, d, c) and (d, b, c) oriented like the old ones. The interior edges are tried in a seeded
    random order, and one is skipped when one of its two triangles was touched by an earlier flip
    (so the flips are independent), when (c, d) is an edge of the input or of an earlier flip, when
    a or b would drop below valence 3, or when the flip would fold or degenerate the surface (a new
    triangle whose normal has a non-positive dot product with both old triangles' normals, or
    whose area is below 1e-12 times the mean area).

    Promised and checked: the vertex array is unchanged (positions and order); the number of edges
    is unchanged; exactly ``round(fraction * n_edges)`` edges of the result are not edges of the
    input; closed stays closed; every edge is in at most two triangles. A polygon mesh is
    fan-triangulated first (the result has triangles).

    Parameters
    ----------
    mesh : Mesh
    strength : int, default 3
        1 .. 5, see above.
    fraction : float, optional
        Overrides the table: the fraction of the edges to flip, in (0, 1].
    seed : int
        Seeds the order in which edges are tried (``np.random.default_rng``).

    Raises
    ------
    SpecdescError
        On a strength other than 1..5, a fraction out of range, or when fewer flips than the target
        are possible (the message says how many were).
    """
    frac = at_strength("flips", TABLE, strength)
    if fraction is not None:
        if isinstance(fraction, bool) or not 0 < float(fraction) <= 1:
            raise SpecdescError(f"flips fraction must be in (0, 1], got {fraction!r}")
        frac = float(fraction)
    tri = triangle_mesh(mesh)
    v = tri.verts
    t = np.array(tri.triangles, dtype=np.int64)
    n, n_faces = tri.n_verts, len(t)
    edges = tri.edges
    n_edges = len(edges)
    target = round(frac * n_edges)

    # half-edges (a -> b) of face f, opposite vertex c; pair each interior edge's two half-edges
    a = t.ravel()
    b = t[:, [1, 2, 0]].ravel()
    c = t[:, [2, 0, 1]].ravel()
    face = np.repeat(np.arange(n_faces), 3)
    key = np.minimum(a, b) * n + np.maximum(a, b)
    order = np.argsort(key, kind="stable")
    ks = key[order]
    uniq, start, count = np.unique(ks, return_index=True, return_counts=True)
    if (count > 2).any():
        raise SpecdescError(f"{int((count > 2).sum())} edges are in more than two triangles; flips need a manifold",
                            mesh.name)
    pair = start[count == 2]
    h1, h2 = order[pair], order[pair + 1]  # h1: a -> b in f1 (c opposite); h2: b -> a in f2 (d opposite)
    ea, eb, ec, ed = a[h1], b[h1], c[h1], c[h2]
    f1, f2 = face[h1], face[h2]
    ok = b[h2] == ea  # consistently oriented pair (a -> b, b -> a)

    # geometry, per candidate, vectorized: the flipped faces touch only untouched (original) faces
    def normal(i, j, k):
        return np.cross(v[j] - v[i], v[k] - v[i])

    n1, n2 = normal(ea, eb, ec), normal(eb, ea, ed)
    n3, n4 = normal(ea, ed, ec), normal(ed, eb, ec)
    mean_area2 = 2.0 * tri.triangle_areas().mean()

    def folds(nn):
        return (np.einsum("ij,ij->i", nn, n1) <= 0) & (np.einsum("ij,ij->i", nn, n2) <= 0)

    ok &= ~folds(n3) & ~folds(n4)
    ok &= (np.linalg.norm(n3, axis=1) >= 1e-12 * mean_area2) & (np.linalg.norm(n4, axis=1) >= 1e-12 * mean_area2)
    ok &= ec != ed

    valence = np.bincount(edges.ravel(), minlength=n).astype(np.int64)
    have = set(uniq.tolist())  # input edges and every edge a flip made: (c, d) must be new to both
    touched = np.zeros(n_faces, dtype=bool)
    rng = np.random.default_rng(seed)
    done = 0
    if target > 0:
        cand = rng.permutation(np.flatnonzero(ok))
        for i, ia, ib, ic, id_, g1, g2 in zip(cand.tolist(), ea[cand].tolist(), eb[cand].tolist(), ec[cand].tolist(),
                                              ed[cand].tolist(), f1[cand].tolist(), f2[cand].tolist()):
            if touched[g1] or touched[g2] or valence[ia] <= 3 or valence[ib] <= 3:
                continue
            k = min(ic, id_) * n + max(ic, id_)
            if k in have:
                continue
            have.add(k)
            touched[g1] = touched[g2] = True
            t[g1] = (ia, id_, ic)
            t[g2] = (id_, ib, ic)
            valence[ia] -= 1
            valence[ib] -= 1
            valence[ic] += 1
            valence[id_] += 1
            done += 1
            if done == target:
                break
    if done < target:
        raise SpecdescError(f"only {done} independent edge flips were possible ({done / n_edges:.1%} of the {n_edges} "
                            f"edges), the target is {target} ({frac:.1%})", mesh.name)
    out = Mesh._from_csr(v, t.ravel(), np.arange(0, 3 * n_faces + 1, 3), mesh.name)
    _check(tri, out, target, mesh.name)
    return out


def _check(tri: Mesh, out: Mesh, target: int, name: str | None) -> None:
    if not np.array_equal(out.verts, tri.verts):
        raise SpecdescError("edge flips moved vertices", name)
    e_in, e_out = tri.edges, out.edges
    if len(e_out) != len(e_in):
        raise SpecdescError(f"edge flips changed the number of edges from {len(e_in)} to {len(e_out)}", name)
    n = tri.n_verts
    new = int((~np.isin(e_out[:, 0] * n + e_out[:, 1], e_in[:, 0] * n + e_in[:, 1])).sum())
    if new != target:
        raise SpecdescError(f"edge flips made {new} new edges, expected {target}", name)
    counts = edge_use(out.triangles, n)[2]
    if (counts > 2).any():
        raise SpecdescError(f"edge flips made {int((counts > 2).sum())} edges shared by more than two faces", name)
    if tri.is_closed() and not out.is_closed():
        raise SpecdescError("edge flips opened a closed surface", name)
