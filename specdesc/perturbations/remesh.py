"""Remeshing (SHREC'10 "sampling" of the surface): a new triangulation of the same surface, at a
resolution set by the area (quadric edge collapse, pymeshlab, then tangential relaxation with every
vertex projected back onto the input's surface)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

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
#: 0.29-0.36 L; vertices, edges and faces sampled)
HAUSDORFF_BOUND = 1.5

#: the area is promised within this relative change (measured on every TOSCA shape: at most 1.8% at
#: strengths 1-4, 3.2% at strength 5)
AREA_BOUND = 0.05

#: an input with fewer than this times the target's vertices is first split 1-to-4 at its edge
#: midpoints (which leaves the surface as it is), so that the collapse has vertices to choose from
SUBDIVIDE_BELOW = 2.0

#: tangential relaxation after the collapse: this many steps, each moving every vertex this fraction of
#: the way to the centroid of its neighbours within the tangent plane, then onto the input's surface
RELAX_STEPS = 3
RELAX_STEP = 0.5

#: at most this fraction of the result's vertices may be the input's own (within 1e-6 L of one): the
#: result is a resampling of the surface, not a coarser triangulation of the input's vertices
#: (measured on every TOSCA shape at every strength: at most 2.7%)
SURVIVING_BOUND = 0.05

#: a relaxation move is made only where the input's surface below the new position faces the vertex's
#: own normal within this cosine (about 45 degrees)
AGREE = 0.7

#: a vertex whose neighbours' centroid lies more than this many mean edge lengths off its tangent plane
#: (a tip, a ridge, a limb a few edges around) is not relaxed
FEATURE = 0.35

#: nor one whose angle deficit (2 pi minus its triangles' angles) exceeds this many radians: a tip of a
#: thin part (an ear, a fin), whose normal points sideways so that its rise above its neighbours is small
TIP = 0.5

#: the collapse's penalty of thin triangles (pymeshlab's qualitythr, 0..1)
QUALITY = 1.0


@register_perturbation("remesh", keep=True, size=lambda p, n: int(COUNT_RANGE[1] * 2 / (np.sqrt(3) * (p.get("edge_length") or at_strength("remesh", TABLE, p.get("strength", 3))) ** 2)),
                       label="remesh", strengths="target edge length 0.010, 0.014, 0.020, 0.028, 0.040 x sqrt(area) (about 11.5k, 5.9k, 2.9k, 1.5k, 720 vertices)")
def remesh(mesh: Mesh, *, strength: Strength = 3, edge_length: float | None = None, seed: int = 0) -> Mesh:
    """A new triangulation of the same surface with about ``2 A / (sqrt(3) L^2)`` vertices, ``L = c sqrt(A)``.

    The target does not depend on the input's triangulation: a surface of area A gets about that many
    vertices whatever its resolution was. Two steps:

    1. Garland and Heckbert's quadric edge collapse to ``2 A / (sqrt(3) L^2)`` vertices (an input with
       fewer than :data:`SUBDIVIDE_BELOW` times that many is first split at its edge midpoints, which
       keeps its surface), the collapsed vertices placed where they least move the surface, thin
       triangles penalized, no face flipped and the topology kept;
    2. :data:`RELAX_STEPS` steps of tangential relaxation (:func:`relax_onto`): every vertex moves
       towards its neighbours' centroid along the surface and keeps its height over the input's, tips
       and ridges held. The collapse alone was a coarser triangulation of the input more than a
       resampling: a median 43% and 18% of its vertices were the input's own at strengths 1-2.

    Measured on the 76 TOSCA shapes at every strength (issue 32; 380 of 380 made): the input's own
    vertices a median 0.4%, 0.4%, 0.2%, 0% and 0% of the result at strengths 1-5 (at most 2.7%); the
    two-sided Hausdorff distance a median 0.29-0.36 L, at most 0.92 L; the area a median -0.6%,
    -0.6%, -0.7%, -1.0% and -1.6% (at most -3.2%, strength 5: edges of length L are chords of the
    thin limbs); the edge-length spread (standard deviation over mean) 0.42-0.47, against about 0.5
    after the collapse alone. An isotropic remeshing (pymeshlab's explicit remeshing, used before
    issue 22) lost 3.7-27% of the area, thin limbs first, and moved the eigenvalues 6-60%.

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
    Hausdorff distance between the surfaces (vertices, edges and faces sampled, :func:`hausdorff_samples`
    on the faces) below :data:`HAUSDORFF_BOUND` ``* L``; the area within :data:`AREA_BOUND` of the
    input's; at most :data:`SURVIVING_BOUND` of the result's vertices are the input's own.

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
    out = relax_onto(out, tri)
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
    kept = surviving_fraction(out, tri, 1e-6 * L)
    if kept > SURVIVING_BOUND:
        raise SpecdescError(f"{100 * kept:.1f}% of the remeshed vertices are the input's own (allowed "
                            f"{100 * SURVIVING_BOUND:g}%)", mesh.name)
    n = hausdorff_samples(tri.area, L)
    h = max(hausdorff_to(out, tri, n), hausdorff_to(tri, out, n))
    if not h < HAUSDORFF_BOUND * L:
        raise SpecdescError(f"the remeshed surface is {h / L:.2f} target edge lengths from the input "
                            f"(allowed {HAUSDORFF_BOUND}, both ways)", mesh.name)
    return out


def relax_onto(mesh: Mesh, surface: Mesh, steps: int = RELAX_STEPS, step: float = RELAX_STEP) -> Mesh:
    """Tangential relaxation of ``mesh``'s vertices over ``surface`` (the smoothing step of Botsch and
    Kobbelt's isotropic remeshing, without its splits, collapses and flips).

    Each of ``steps`` steps moves every interior vertex ``step`` of the way to the centroid of its
    neighbours within its tangent plane (the motion's component along the vertex normal removed),
    and then along its normal to the height over ``surface`` it had before the relaxation (libigl's
    AABB closest-point query gives the surface's height below the new position). Keeping each
    vertex's height, rather than putting it on the surface, keeps what the quadric placement did
    for the area (chords of a curved surface are shorter than the surface); moving along the normal
    only, rather than to the closest point, keeps vertices from gathering at convex corners. A
    vertex stays where it was when its neighbours' centroid lies more than :data:`FEATURE` mean edge
    lengths off its tangent plane or its angle deficit exceeds :data:`TIP` (a tip, a ridge, a limb a
    few edges around: moving it would cut the feature off), when the surface below its new position faces away from its normal (more than
    about 45 degrees: across a crease or a thin part), or when its move would turn an incident
    triangle by more than 90 degrees or shrink it below a tenth of its area. A boundary vertex moves the
    same way along the boundary (towards the middle of its two boundary neighbours, then to the closest
    point of the input's boundary edges); one where the boundary branches does not move. The
    connectivity is unchanged.
    """
    import igl

    from ..mesh.core import edge_use, vertex_normals

    V = np.array(mesh.verts, dtype=np.float64)
    T = np.asarray(mesh.triangles, dtype=np.int64)
    n = len(V)
    e = mesh.edges
    nbr = sp.coo_matrix((np.ones(2 * len(e)), (np.r_[e[:, 0], e[:, 1]], np.r_[e[:, 1], e[:, 0]])), shape=(n, n)).tocsr()
    deg = np.asarray(nbr.sum(axis=1)).ravel()
    sides, inv, counts = edge_use(T, n)
    be = sides[counts[inv] == 1]  # boundary sides (each once: a boundary edge has one triangle)
    on_boundary = np.zeros(n, dtype=bool)
    on_boundary[be.ravel()] = True
    bnbr = sp.coo_matrix((np.ones(2 * len(be)), (np.r_[be[:, 0], be[:, 1]], np.r_[be[:, 1], be[:, 0]])),
                         shape=(n, n)).tocsr()
    bdeg = np.asarray(bnbr.sum(axis=1)).ravel()
    free = (deg > 0) & ~on_boundary
    glide = on_boundary & (bdeg == 2)  # moves along the boundary
    SV = np.ascontiguousarray(surface.verts, dtype=np.float64)
    SF = np.ascontiguousarray(surface.triangles, dtype=np.int64)
    s_sides, s_inv, s_counts = edge_use(SF, len(SV))
    SE = np.ascontiguousarray(s_sides[s_counts[s_inv] == 1], dtype=np.int64)
    glide &= len(SE) > 0
    s_normals = np.cross(SV[SF[:, 1]] - SV[SF[:, 0]], SV[SF[:, 2]] - SV[SF[:, 0]])
    s_normals /= np.maximum(np.linalg.norm(s_normals, axis=1), 1e-300)[:, None]
    normals = vertex_normals(Mesh(V, T))
    _, _, C = igl.point_mesh_squared_distance(V, SV, SF)
    height = np.einsum("ij,ij->i", V - C, normals)  # over the surface, along the vertex normal
    for _ in range(int(steps)):
        d = (nbr @ V) / np.maximum(deg, 1)[:, None] - V
        rise = np.einsum("ij,ij->i", d, normals)
        d -= rise[:, None] * normals
        # a vertex that stands out of its neighbours' plane (a tip, a ridge, a thin part a few edges
        # around) keeps its place: moving it would cut the feature off
        ell = np.linalg.norm(V[e[:, 0]] - V[e[:, 1]], axis=1)
        reach = (np.bincount(e[:, 0], ell, n) + np.bincount(e[:, 1], ell, n)) / np.maximum(deg, 1)
        feature = (np.abs(rise) > FEATURE * reach) | (np.abs(_angle_deficit(V, T)) > TIP)
        P = V + step * d
        _, face, C = igl.point_mesh_squared_distance(P, SV, SF)
        P += (np.einsum("ij,ij->i", C - P, normals) + height)[:, None] * normals
        # where the surface below the new position faces away from the vertex (a thin part, a crease
        # the move would cross), the vertex stays
        stay = ~free | feature | (np.einsum("ij,ij->i", s_normals[face], normals) < AGREE)
        P[stay] = V[stay]
        if glide.any():
            g = np.flatnonzero(glide)
            Q = V[g] + step * ((bnbr[g] @ V) / 2.0 - V[g])
            P[g] = igl.point_mesh_squared_distance(Q, SV, SE)[2]
        V = _without_folds(V, P, T)
        normals = vertex_normals(Mesh(V, T))
    return Mesh(V, T, name=mesh.name)


def _angle_deficit(V: np.ndarray, T: np.ndarray) -> np.ndarray:
    """(n,) 2 pi minus the sum of the triangle angles at each vertex (a vertex's discrete Gaussian
    curvature times its area; large at tips, whose neighbours all lie to one side)."""
    out = np.full(len(V), 2.0 * np.pi)
    for k in range(3):
        a, b, c = T[:, k], T[:, (k + 1) % 3], T[:, (k + 2) % 3]
        u, w = V[b] - V[a], V[c] - V[a]
        ang = np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), np.einsum("ij,ij->i", u, w))
        out -= np.bincount(a, ang, len(V))
    return out


def _without_folds(old: np.ndarray, new: np.ndarray, T: np.ndarray) -> np.ndarray:
    """``new`` positions, except that the vertices of triangles the move would turn by more than 90
    degrees or shrink below a tenth of their area keep their ``old`` ones (repeated until none does)."""
    out = new.copy()
    n0 = np.cross(old[T[:, 1]] - old[T[:, 0]], old[T[:, 2]] - old[T[:, 0]])
    a0 = np.linalg.norm(n0, axis=1)
    for _ in range(10):
        n1 = np.cross(out[T[:, 1]] - out[T[:, 0]], out[T[:, 2]] - out[T[:, 0]])
        bad = (np.einsum("ij,ij->i", n0, n1) <= 0) | (np.linalg.norm(n1, axis=1) < 0.1 * a0)
        if not bad.any():
            break
        back = np.unique(T[bad])
        out[back] = old[back]
    return out


def surviving_fraction(out: Mesh, mesh: Mesh, tol: float) -> float:
    """The fraction of ``out``'s vertices within ``tol`` of one of ``mesh``'s."""
    from scipy.spatial import cKDTree

    d, _ = cKDTree(np.asarray(mesh.verts)).query(np.asarray(out.verts), k=1, distance_upper_bound=tol)
    return float(np.isfinite(d).mean())


def hausdorff_samples(area: float, L: float) -> int:
    """Face samples for the Hausdorff check: four per ``L x L`` of area (spacing about L / 2, so a
    deviation over :data:`HAUSDORFF_BOUND` ``* L`` wider than an edge cannot fall between samples),
    besides every vertex and points along every edge."""
    return int(max(5000, 4.0 * area / L**2))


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
