"""Remeshing (SHREC'10 "sampling"): a new, isotropic triangulation of the same surface (pymeshlab)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh
from . import register_perturbation
from .strength import Strength, at_strength, triangle_mesh

#: target edge length per strength, relative to sqrt(area): about 11.5k, 5.9k, 2.9k, 1.5k, 720 vertices
TABLE = (0.010, 0.014, 0.020, 0.028, 0.040)

#: the vertex count is promised within this factor range of 2 * area / (sqrt(3) * L^2) (measured:
#: 0.89..1.07 on icospheres, blobs and tori, 0.66..1.08 on one TOSCA shape of each class, every strength)
COUNT_RANGE = (0.5, 2.0)

#: the surface of the result is promised within this many target edge lengths L of the input's
#: (measured, output's vertices, edges and faces sampled: <= 0.10 L on smooth shapes, <= 0.98 L on TOSCA)
HAUSDORFF_BOUND = 1.5

#: remeshing iterations (split, collapse, flip, smooth, reproject); 8 run in ~1 s on 52k vertices
ITERATIONS = 8

#: dihedral angle (degrees) above which an edge is a crease the remesher keeps; 90 rather than
#: pymeshlab's 30, which on scanned shapes keeps so many creases that the count misses the target 3x
FEATURE_DEGREES = 90.0


@register_perturbation("remesh")
def remesh(mesh: Mesh, *, strength: Strength = 3, edge_length: float | None = None, seed: int = 0) -> Mesh:
    """Isotropic explicit remeshing to a target edge length ``L = c * sqrt(area)``.

    The vertices are new (the input's are not kept), the target does not depend on the input's
    triangulation: a surface of area A gets about ``2 A / (sqrt(3) L^2)`` vertices whatever its
    resolution was.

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

    Promised and checked: the vertex count within :data:`COUNT_RANGE` (a factor) of
    ``2 A / (sqrt(3) L^2)``; as many connected components as the input; a closed input gives a
    closed result; the one-sided Hausdorff distance from the result's surface (vertices, edges and
    faces sampled) to the input's below :data:`HAUSDORFF_BOUND` ``* L``. Not promised: the reverse
    distance. Features thinner than L (fingers at strength 5) may be lost; measured up to 6 L on
    TOSCA's david0 at strength 5, 4 L at strength 1. The surface-distance guard of pymeshlab that
    would prevent that costs 20x the time.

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
    out = _isotropic(tri, L)
    predicted = 2.0 * tri.area / (np.sqrt(3.0) * L**2)
    ratio = out.n_verts / predicted
    if not COUNT_RANGE[0] <= ratio <= COUNT_RANGE[1]:
        raise SpecdescError(f"remeshing gave {out.n_verts} vertices, {ratio:.2f} times the predicted {predicted:.0f} "
                            f"(allowed {COUNT_RANGE[0]}..{COUNT_RANGE[1]})", mesh.name)
    c_in, c_out = tri.components()[0], out.components()[0]
    if c_in != c_out:
        raise SpecdescError(f"remeshing changed the number of components from {c_in} to {c_out}", mesh.name)
    if tri.is_closed() and not out.is_closed():
        raise SpecdescError("remeshing opened a closed surface", mesh.name)
    h = hausdorff_to(out, tri)
    if not h < HAUSDORFF_BOUND * L:
        raise SpecdescError(f"the remeshed surface is {h / L:.2f} target edge lengths from the input "
                            f"(allowed {HAUSDORFF_BOUND})", mesh.name)
    return out


def _pm_mesh(mesh: Mesh):
    import pymeshlab

    return pymeshlab.Mesh(vertex_matrix=np.asarray(mesh.verts, dtype=np.float64),
                          face_matrix=np.asarray(mesh.triangles, dtype=np.int32))


def _isotropic(mesh: Mesh, L: float) -> Mesh:
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(_pm_mesh(mesh))
    # every parameter explicit: pymeshlab remembers a filter's last values within a process
    ms.meshing_isotropic_explicit_remeshing(
        iterations=ITERATIONS, adaptive=False, selectedonly=False, targetlen=pymeshlab.PureValue(L),
        featuredeg=FEATURE_DEGREES, checksurfdist=False, maxsurfdist=pymeshlab.PureValue(L), splitflag=True,
        collapseflag=True, swapflag=True, smoothflag=True, reprojectflag=True)
    ms.meshing_remove_unreferenced_vertices()
    m = ms.current_mesh()
    return Mesh(m.vertex_matrix(), m.face_matrix(), name=mesh.name)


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
