"""Remeshing (SHREC'10 "sampling" of the surface): a new triangulation of the same surface, at a
resolution set by the area (quadric edge collapse, pymeshlab)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh
from .base import Strength, at_strength, register_perturbation
from .downsample import _collapse
from .edit import triangle_mesh

#: target edge length per strength, relative to sqrt(area): about 11.5k, 5.9k, 2.9k, 1.5k, 720 vertices
TABLE = (0.010, 0.014, 0.020, 0.028, 0.040)

#: the vertex count is promised within this factor range of 2 * area / (sqrt(3) * L^2) (measured on
#: every TOSCA shape at every strength: 1.00..1.08)
COUNT_RANGE = (0.5, 2.0)

#: the two-sided Hausdorff distance between the result's surface and the input's is promised below this
#: many target edge lengths L (measured on every TOSCA shape at every strength: at most 0.92 L, median
#: 0.15-0.27 L; vertices, edges and faces sampled)
HAUSDORFF_BOUND = 1.5

#: the area is promised within this relative change (measured on every TOSCA shape: at most 0.75% at
#: strengths 1-4, 1.9% at strength 5)
AREA_BOUND = 0.05

#: an input with fewer than this times the target's vertices is first split 1-to-4 at its edge
#: midpoints (which leaves the surface as it is), so that the collapse has vertices to choose from
SUBDIVIDE_BELOW = 4.0

#: the collapse's penalty of thin triangles (pymeshlab's qualitythr, 0..1)
QUALITY = 1.0


@register_perturbation("remesh", keep=True, size=lambda p, n: int(COUNT_RANGE[1] * 2 / (np.sqrt(3) * (p.get("edge_length") or at_strength("remesh", TABLE, p.get("strength", 3))) ** 2)),
                       label="remesh", strengths="target edge length 0.010, 0.014, 0.020, 0.028, 0.040 x sqrt(area) (about 11.5k, 5.9k, 2.9k, 1.5k, 720 vertices)")
def remesh(mesh: Mesh, *, strength: Strength = 3, edge_length: float | None = None, seed: int = 0) -> Mesh:
    """A new triangulation of the same surface with about ``2 A / (sqrt(3) L^2)`` vertices, ``L = c sqrt(A)``.

    The target does not depend on the input's triangulation: a surface of area A gets about that many
    vertices whatever its resolution was. The triangulation is Garland and Heckbert's quadric edge
    collapse to ``2 A / (sqrt(3) L^2)`` vertices (an input with fewer than :data:`SUBDIVIDE_BELOW`
    times that many is first split at its edge midpoints, which keeps its surface), with the
    collapsed vertices placed where they least move the surface, thin triangles penalized, no face
    flipped and the topology kept.

    It keeps the surface, and the spectrum with it: measured on the 76 TOSCA shapes (the
    ``benchmarks/README.md`` remesh study), the two-sided Hausdorff distance to the input is at most
    0.92 L, the area changes by at most 0.75% at strengths 1-4 and 1.9% at 5, and the first 33
    nonzero cotangent eigenvalues move by a median 0.07%, 0.38%, 0.79%, 1.4% and 2.6% at strengths
    1-5. An isotropic remeshing (pymeshlab's explicit remeshing, used before) lost 3.7-27% of the
    area, thin limbs first, and moved the eigenvalues 6-60%: features thinner than L went, so the
    benchmark measured the loss of the surface more than the new triangulation.

    What it is not: isotropic (edges are shorter where the surface curves; their spread, standard
    deviation over mean, is about 0.5), nor made of new vertices only (at strengths 1-2 a median 43%
    and 18% of the vertices are the input's own; 7-13% at 3-5).

    Strengths, ``c`` (target edge length over sqrt(area)), and the vertex count that follows:

    ====== ===== ==========
    s      c     vertices
    ====== ===== ==========
    1      0.010 ~11,500
    2      0.014 ~5,900
    3      0.020 ~2,900
    4      0.028 ~1,500
    5      0.040 ~720
    ====== ===== ==========

    Promised and checked: the vertex count within :data:`COUNT_RANGE` (a factor) of the target; as
    many connected components as the input; a closed input gives a closed result; the two-sided
    Hausdorff distance between the surfaces (vertices, edges and faces sampled) below
    :data:`HAUSDORFF_BOUND` ``* L``; the area within :data:`AREA_BOUND` of the input's.

    Parameters
    ----------
    mesh : Mesh
        Triangle or polygon mesh (polygons are fan-triangulated first).
    strength : int, default 3
        1 (finest) .. 5 (coarsest).
    edge_length : float, optional
        Overrides the table: the target edge length relative to sqrt(area), in (0, 1).
    seed : int
        Unused: the remeshing is deterministic; accepted like every perturbation's.

    Raises
    ------
    SpecdescError
        On a strength other than 1..5, an edge length out of range, or when a check fails.
    """
    c = at_strength("remesh", TABLE, strength)
    if edge_length is not None:
        if isinstance(edge_length, bool) or not 0 < float(edge_length) < 1:
            raise SpecdescError(f"remesh edge_length must be in (0, 1) (relative to sqrt(area)), got {edge_length!r}")
        c = float(edge_length)
    tri = triangle_mesh(mesh)
    L = c * np.sqrt(tri.area)
    predicted = 2.0 * tri.area / (np.sqrt(3.0) * L**2)
    fine = tri
    while fine.n_verts < SUBDIVIDE_BELOW * predicted:
        fine = midpoint_subdivide(fine)
    out = _collapse(fine, max(4, int(round(2 * predicted))), quality=QUALITY, keep_normals=True)
    used = out.referenced()
    out = out if used.all() else out.submesh_vertices(used)[0]
    ratio = out.n_verts / predicted
    if not COUNT_RANGE[0] <= ratio <= COUNT_RANGE[1]:
        raise SpecdescError(f"remeshing gave {out.n_verts} vertices, {ratio:.2f} times the predicted {predicted:.0f} "
                            f"(allowed {COUNT_RANGE[0]}..{COUNT_RANGE[1]})", mesh.name)
    c_in, c_out = tri.components()[0], out.components()[0]
    if c_in != c_out:
        raise SpecdescError(f"remeshing changed the number of components from {c_in} to {c_out}", mesh.name)
    if tri.is_closed() and not out.is_closed():
        raise SpecdescError("remeshing opened a closed surface", mesh.name)
    da = out.area / tri.area - 1
    if not abs(da) <= AREA_BOUND:
        raise SpecdescError(f"remeshing changed the area by {100 * da:+.1f}% (allowed {100 * AREA_BOUND:g}%)",
                            mesh.name)
    h = max(hausdorff_to(out, tri), hausdorff_to(tri, out))
    if not h < HAUSDORFF_BOUND * L:
        raise SpecdescError(f"the remeshed surface is {h / L:.2f} target edge lengths from the input "
                            f"(allowed {HAUSDORFF_BOUND}, both ways)", mesh.name)
    return out


def midpoint_subdivide(mesh: Mesh) -> Mesh:
    """Every triangle split into four at its edge midpoints (orientation kept): the same surface,
    four times the faces."""
    V, T = np.asarray(mesh.verts), np.asarray(mesh.triangles, dtype=np.int64)
    n = len(V)
    ends = np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]])  # the sides, triangle by triangle
    lo, hi = ends.min(axis=1), ends.max(axis=1)
    keys, first, where = np.unique(lo * n + hi, return_index=True, return_inverse=True)
    mid = 0.5 * (V[lo[first]] + V[hi[first]])
    ab, bc, ca = (n + where.reshape(3, -1))
    a, b, c = T.T
    faces = np.concatenate([np.c_[a, ab, ca], np.c_[ab, b, bc], np.c_[ca, bc, c], np.c_[ab, bc, ca]])
    return Mesh(np.vstack([V, mid]), faces, name=mesh.name)


def _pm_mesh(mesh: Mesh):
    import pymeshlab

    return pymeshlab.Mesh(vertex_matrix=np.asarray(mesh.verts, dtype=np.float64),
                          face_matrix=np.asarray(mesh.triangles, dtype=np.int32))


def hausdorff_to(mesh_a: Mesh, mesh_b: Mesh, n_samples: int | None = None) -> float:
    """One-sided Hausdorff distance from ``mesh_a``'s surface to ``mesh_b``'s (pymeshlab).

    The largest distance from a sample of ``mesh_a`` (every vertex, points along every edge, and
    ``n_samples`` points on its faces, default ``max(20000, 10 * n_faces)``) to the nearest point
    of ``mesh_b``'s triangles (exact point-triangle distance).
    """
    import pymeshlab

    a, b = triangle_mesh(mesh_a), triangle_mesh(mesh_b)
    n = int(n_samples) if n_samples is not None else max(20000, 10 * len(a.triangles))
    ms = pymeshlab.MeshSet()
    ms.add_mesh(_pm_mesh(a))
    ms.add_mesh(_pm_mesh(b))
    far = 10.0 * max(a.bbox_diagonal, b.bbox_diagonal) + 1.0
    r = ms.get_hausdorff_distance(sampledmesh=0, targetmesh=1, savesample=False, samplevert=True, sampleedge=True,
                                  samplefauxedge=False, sampleface=True, samplenum=n,
                                  maxdist=pymeshlab.PureValue(far))
    return float(r["max"])
