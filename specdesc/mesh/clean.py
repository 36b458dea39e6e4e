"""Mesh cleaning with a report of every step.

The steps, in order:

0. weld vertices at identical positions (within ``weld_tolerance``), as a triangle soup (each face
   with its own corners, as many STL-derived files are) or a mesh unwelded along a seam needs;
1. drop faces that repeat a vertex index (``[3, 7, 3]``);
2. drop duplicate faces (the same vertex set, whatever the order or orientation);
3. optionally (the cotangent path) drop zero-area faces, whose cotangents are infinite;
4. remove unreferenced vertices, isolated ones included;
5. count connected components of the edge graph, and warn when there are so many that the mesh is
   most likely an unwelded soup (four or more, with fewer than
   :data:`SUSPICIOUS_FACES_PER_COMPONENT` faces each).

Each step is counted in a :class:`CleanReport`; nothing is silently changed. A point cloud's cleaning
(:func:`clean_points`) merges exact duplicate points, counted in the same report.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError
from .core import Mesh, unique_rows
from .pointcloud import PointCloud

log = logging.getLogger(__name__)

#: a triangle counts as zero-area when its area is at most this fraction of the mean triangle area
ZERO_AREA_RTOL = 1e-12
#: more components than one per this many faces (and at least SUSPICIOUS_MIN_COMPONENTS) is reported
#: as suspicious: a soup has one per face
SUSPICIOUS_FACES_PER_COMPONENT = 10
SUSPICIOUS_MIN_COMPONENTS = 4


@dataclass(frozen=True)
class CleanReport:
    """What :func:`clean_mesh` did to a mesh (or :func:`clean_points` to a point cloud).

    Made by the cleaning functions; its fields are its attributes. Frozen: two reports compare
    equal when every field but ``vertex_map`` does.

    Parameters
    ----------
    source : str or None
        The mesh's name.
    n_verts_in, n_faces_in : int
        Sizes before cleaning.
    n_verts, n_faces : int
        Sizes after cleaning.
    welded_verts : int
        Vertices merged into another at the same position (within the weld tolerance).
    repeated_index_faces, duplicate_faces, zero_area_faces : int
        Faces dropped by each rule.
    unreferenced_verts : int
        Vertices removed because no face uses them (isolated vertices included).
    n_components : int
        Connected components of the cleaned mesh's edge graph (of a point cloud: of the operator's
        neighbourhood graph, filled in when the operator is built).
    kind : {"mesh", "pointcloud"}, default "mesh"
        What was cleaned.
    duplicate_points : int
        Points of a point cloud merged into an earlier one at exactly the same position.
    vertex_map : (n_verts_in,) int array, optional
        New index of each input vertex: -1 where removed, a welded vertex's (or duplicate point's)
        the index of the vertex it was merged into.

    Examples
    --------
    >>> from specdesc import Mesh, clean_mesh
    >>> dirty = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [9, 9, 9]], [[0, 1, 2], [2, 1, 0]], name="dirty")
    >>> _, report = clean_mesh(dirty)
    >>> report
    CleanReport(source='dirty', n_verts_in=4, n_faces_in=2, n_verts=3, n_faces=1, welded_verts=0,
                repeated_index_faces=0, duplicate_faces=1, zero_area_faces=0, unreferenced_verts=1,
                n_components=1, kind='mesh', duplicate_points=0)
    >>> print(report)
    dirty: dropped 1 duplicate faces; removed 1 unreferenced (isolated) vertices
    >>> report.vertex_map.tolist()
    [0, 1, 2, -1]
    """

    source: str | None
    n_verts_in: int
    n_faces_in: int
    n_verts: int
    n_faces: int
    welded_verts: int = 0
    repeated_index_faces: int = 0
    duplicate_faces: int = 0
    zero_area_faces: int = 0
    unreferenced_verts: int = 0
    n_components: int = 1
    kind: str = "mesh"
    duplicate_points: int = 0
    vertex_map: np.ndarray = field(default=None, repr=False, compare=False)

    @property
    def changed(self) -> bool:
        """True when cleaning changed anything: merged vertices or points, or dropped faces or vertices."""
        return bool(self.welded_verts or self.repeated_index_faces or self.duplicate_faces or self.zero_area_faces
                    or self.unreferenced_verts or self.duplicate_points)

    @property
    def suspicious_components(self) -> bool:
        """At least :data:`SUSPICIOUS_MIN_COMPONENTS` components, more than one per
        :data:`SUSPICIOUS_FACES_PER_COMPONENT` faces."""
        return (self.kind == "mesh" and self.n_components >= SUSPICIOUS_MIN_COMPONENTS
                and self.n_components * SUSPICIOUS_FACES_PER_COMPONENT > self.n_faces)

    def messages(self) -> list[str]:
        """One line per step that changed something, plus the component count when above one.

        Returns
        -------
        list of str
            The lines, in the order of the steps (empty for a clean mesh of one component); with
            :attr:`suspicious_components`, the last one asks whether the mesh is a triangle soup.

        Examples
        --------
        >>> import numpy as np
        >>> from specdesc import Mesh, clean_mesh
        >>> from specdesc.mesh.shapes import icosphere
        >>> sphere = icosphere(1)
        >>> corners = sphere.verts[sphere.faces].reshape(-1, 3)  # every face with its own three corners
        >>> soup = Mesh(corners, np.arange(len(corners)).reshape(-1, 3))
        >>> clean_mesh(soup)[1].messages()
        ['welded 198 vertices at the position of another']
        >>> clean_mesh(sphere)[1].messages()
        []
        """
        out = []
        if self.duplicate_points:
            out.append(f"merged {self.duplicate_points} duplicate points")
        if self.welded_verts:
            out.append(f"welded {self.welded_verts} vertices at the position of another")
        if self.repeated_index_faces:
            out.append(f"dropped {self.repeated_index_faces} faces with a repeated vertex index")
        if self.duplicate_faces:
            out.append(f"dropped {self.duplicate_faces} duplicate faces")
        if self.zero_area_faces:
            out.append(f"dropped {self.zero_area_faces} zero-area faces")
        if self.unreferenced_verts:
            out.append(f"removed {self.unreferenced_verts} unreferenced (isolated) vertices")
        if self.suspicious_components:
            out.append(f"{self.n_components} connected components for {self.n_faces} faces: a triangle soup or "
                       f"an unwelded mesh? (weld_tolerance welds vertices closer than it)")
        elif self.n_components > 1:
            out.append(f"{self.n_components} connected components")
        return out

    def as_dict(self) -> dict:
        """Every field but ``vertex_map`` as a plain dict, in field order (for JSON reports).

        Returns
        -------
        dict
            ``{field name: value}``: ``source``, the counts and ``kind``.

        Examples
        --------
        >>> from specdesc.mesh.shapes import icosphere
        >>> from specdesc import clean_mesh
        >>> d = clean_mesh(icosphere(1))[1].as_dict()
        >>> d["n_verts"], d["n_faces"], d["n_components"], "vertex_map" in d
        (42, 80, 1, False)
        """
        return {
            "source": self.source,
            "n_verts_in": self.n_verts_in,
            "n_faces_in": self.n_faces_in,
            "n_verts": self.n_verts,
            "n_faces": self.n_faces,
            "welded_verts": self.welded_verts,
            "repeated_index_faces": self.repeated_index_faces,
            "duplicate_faces": self.duplicate_faces,
            "zero_area_faces": self.zero_area_faces,
            "unreferenced_verts": self.unreferenced_verts,
            "n_components": self.n_components,
            "kind": self.kind,
            "duplicate_points": self.duplicate_points,
        }

    def __str__(self) -> str:
        msgs = self.messages()
        return f"{self.source or 'mesh'}: " + ("; ".join(msgs) if msgs else "clean")


def clean_mesh(mesh: Mesh, *, drop_zero_area: bool = False, zero_area_rtol: float = ZERO_AREA_RTOL,
               weld_tolerance: float = 0.0) -> tuple[Mesh, CleanReport]:
    """Clean ``mesh`` and report what was done.

    Parameters
    ----------
    mesh : Mesh
        The mesh to clean (not modified: meshes are immutable).
    drop_zero_area : bool, default False
        Also drop faces whose (fan-triangulated) area is at most ``zero_area_rtol`` times the mean
        area of the faces the first steps kept. The cotangent operators need it; the graph operator
        does not.
    zero_area_rtol : float, default 1e-12
        The relative area threshold of ``drop_zero_area`` (:data:`ZERO_AREA_RTOL`).
    weld_tolerance : float, default 0.0
        Vertices at most this far apart (absolute, in the mesh's units) are welded into one, the
        lowest index keeping its position; 0 welds exactly coincident vertices only. Welding is
        transitive: a chain of vertices each within the tolerance of the next becomes one vertex,
        however far apart its ends are.

    Returns
    -------
    mesh : Mesh
        The cleaned mesh (the input object itself when nothing changed), with the input's name.
    report : CleanReport
        What each step did; its ``vertex_map`` maps the input's vertices to the output's.

    Raises
    ------
    SpecdescError
        When no face survives cleaning.

    Examples
    --------
    >>> from specdesc import Mesh, SpecdescError, clean_mesh
    >>> from specdesc.mesh.shapes import icosphere
    >>> dirty = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [9, 9, 9]], [[0, 1, 2], [0, 0, 1]], name="dirty")
    >>> mesh, report = clean_mesh(dirty)
    >>> mesh, report.repeated_index_faces, report.unreferenced_verts
    (Mesh(n_verts=3, n_faces=1 triangles, name='dirty'), 1, 1)
    >>> sphere = icosphere(1)
    >>> clean_mesh(sphere)[0] is sphere  # nothing to do
    True
    >>> try:
    ...     clean_mesh(Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, 1]], name="bad.off"))
    ... except SpecdescError as e:
    ...     print(e)
    bad.off: no valid face left after cleaning (all faces are degenerate)
    """
    n_v0, n_f0 = mesh.n_verts, mesh.n_faces
    src = mesh.name

    # 0. weld coincident vertices: faces point at the first vertex of each position; the others are
    # then unreferenced and go in step 4
    target = weld_targets(mesh.verts, weld_tolerance)
    n_weld = int((target != np.arange(n_v0)).sum())
    if n_weld:
        mesh = Mesh._from_csr(mesh.verts, target[mesh.face_data], mesh.face_offsets, src)
    d, o = mesh.face_data, mesh.face_offsets
    sizes = mesh.face_sizes
    face_id = np.repeat(np.arange(n_f0), sizes)

    # 1. repeated indices inside a face: sort each face's indices, look for equal neighbours
    order = np.lexsort((d, face_id))
    sd = d[order]
    same = (sd[1:] == sd[:-1]) & (face_id[order][1:] == face_id[order][:-1])
    bad = np.zeros(n_f0, dtype=bool)
    bad[face_id[order][1:][same]] = True
    n_rep = int(bad.sum())
    keep = ~bad

    # 2. duplicate faces: identical sorted index tuples (per face size)
    n_dup = 0
    for k in np.unique(sizes[keep]):
        sel = np.flatnonzero(keep & (sizes == k))
        rows = np.sort(d[(o[sel][:, None] + np.arange(k)[None, :])], axis=1)
        _, first = unique_rows(rows, n_v0, return_index=True)
        dup = np.ones(len(sel), dtype=bool)
        dup[first] = False
        n_dup += int(dup.sum())
        keep[sel[dup]] = False

    # 3. zero-area faces (area of the face's fan triangulation)
    n_zero = 0
    if drop_zero_area:
        face_area = _face_areas(mesh)
        ref = face_area[keep].mean() if keep.any() else 0.0
        zero = keep & (face_area <= zero_area_rtol * ref)
        n_zero = int(zero.sum())
        keep &= ~zero

    if not keep.any():
        raise SpecdescError("no valid face left after cleaning (all faces are degenerate)", src)
    out = mesh if keep.all() else mesh.select_faces(keep)

    # 4. unreferenced vertices (the welded ones among them)
    used = out.referenced()
    n_unref = int((~used).sum()) - n_weld
    if n_unref or n_weld:
        out, vmap = out.submesh_vertices(used)
        vmap = vmap[target]  # a welded vertex maps to where its twin went
    else:
        vmap = np.arange(n_v0)

    # 5. components
    n_comp, _ = out.components()
    rep = CleanReport(
        source=src,
        n_verts_in=n_v0,
        n_faces_in=n_f0,
        n_verts=out.n_verts,
        n_faces=out.n_faces,
        welded_verts=n_weld,
        repeated_index_faces=n_rep,
        duplicate_faces=n_dup,
        zero_area_faces=n_zero,
        unreferenced_verts=n_unref,
        n_components=n_comp,
        vertex_map=vmap,
    )
    if rep.suspicious_components:
        log.warning("%s", rep)
    elif rep.changed:
        log.info("%s", rep)
    return out, rep


def largest_component(mesh: Mesh) -> Mesh:
    """The connected component of ``mesh`` with the largest area, unreferenced vertices dropped
    (``mesh`` itself when it is one piece and uses every vertex).

    For a mesh of many pieces (a scan with loose fragments) whose zero modes would be too many
    to solve for; a soup of unwelded faces wants :func:`clean_mesh` with ``weld_tolerance``.

    Parameters
    ----------
    mesh : Mesh
        The mesh; its components are those of :meth:`Mesh.components` (of the edge graph), and a
        component's area is that of its faces' fan triangulation.

    Returns
    -------
    Mesh
        The faces of the largest-area component (ties: the lowest component label) on the vertices
        they use, renumbered in their order; the name is kept.

    Examples
    --------
    >>> from specdesc import largest_component
    >>> from specdesc.mesh.shapes import disjoint_union, icosphere
    >>> two = disjoint_union(icosphere(1), icosphere(0))  # 42 + 12 vertices, 80 + 20 faces
    >>> largest_component(two)
    Mesh(n_verts=42, n_faces=80 triangles, name='icosphere1+icosphere0')
    >>> sphere = icosphere(1)
    >>> largest_component(sphere) is sphere
    True
    """
    n, label = mesh.components()
    if n > 1:
        area = np.bincount(label[mesh.triangles[:, 0]], weights=mesh.triangle_areas(), minlength=n)
        keep_v = label == int(np.argmax(area))
        mesh = mesh.select_faces(keep_v[mesh.face_data[mesh.face_offsets[:-1]]])
    used = mesh.referenced()
    return mesh if used.all() else mesh.submesh_vertices(used)[0]


def _face_areas(mesh: Mesh) -> np.ndarray:
    """(n_faces,) area of each face's fan triangulation."""
    sizes = mesh.face_sizes
    return np.bincount(np.repeat(np.arange(mesh.n_faces), sizes - 2), weights=mesh.triangle_areas(),
                       minlength=mesh.n_faces)


def _has_zero_area(mesh: Mesh, zero_area_rtol: float = ZERO_AREA_RTOL) -> bool:
    area = _face_areas(mesh)
    return bool((area <= zero_area_rtol * area.mean()).any())


def weld_targets(verts: np.ndarray, tolerance: float = 0.0) -> np.ndarray:
    """(n_verts,) index of the vertex each vertex is welded into: the lowest index among those at
    the same position (``tolerance`` 0) or chained within ``tolerance`` of each other."""
    n = len(verts)
    if not tolerance > 0:
        v = verts + 0.0  # -0.0 and 0.0 are one position
        order = np.lexsort(v.T[::-1])  # stable: equal positions stay in index order
        sv = v[order]
        first = np.ones(n, dtype=bool)
        first[1:] = (sv[1:] != sv[:-1]).any(axis=1)
        target = np.empty(n, dtype=np.int64)
        target[order] = order[first][np.cumsum(first) - 1]
        return target
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    pairs = cKDTree(verts).query_pairs(float(tolerance), output_type="ndarray")
    if not len(pairs):
        return np.arange(n, dtype=np.int64)
    g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, label = connected_components(g, directed=False)
    lowest = np.full(label.max() + 1, n, dtype=np.int64)
    np.minimum.at(lowest, label, np.arange(n))
    return lowest[label]


def clean_points(cloud: PointCloud) -> tuple[PointCloud, CleanReport]:
    """Merge the exact duplicates of a point cloud (the first of each position kept, with its normal).

    Duplicates would be neighbours at distance zero: a heat weight of one that says nothing of the
    surface, and a zero-area cell in the robust Laplacian. NaN/inf points never get here (a
    :class:`PointCloud` refuses them, naming its file).

    Parameters
    ----------
    cloud : PointCloud
        The cloud to clean (not modified: point clouds are immutable).

    Returns
    -------
    cloud : PointCloud
        The cleaned cloud (the input object itself when nothing changed), with the input's name.
    report : CleanReport
        Of ``kind="pointcloud"``, counting ``duplicate_points``; its ``n_components`` is 1 until an
        operator's graph counts them, and its ``vertex_map`` sends a duplicate to the point kept for it.

    Examples
    --------
    >>> from specdesc import PointCloud, clean_points
    >>> cloud, report = clean_points(PointCloud([[0, 0, 0], [1, 0, 0], [0, 0, 0]], name="scan.xyz"))
    >>> cloud.n_points, report.duplicate_points, report.vertex_map.tolist()
    (2, 1, [0, 1, 0])
    >>> print(report)
    scan.xyz: merged 1 duplicate points
    """
    n0 = cloud.n_points
    target = weld_targets(cloud.points)
    first = target == np.arange(n0)
    n_dup = int(n0 - first.sum())
    out = cloud if not n_dup else cloud.select(first)
    vmap = np.full(n0, -1, dtype=np.int64)
    vmap[first] = np.arange(int(first.sum()))
    vmap = vmap[target]
    rep = CleanReport(source=cloud.name, n_verts_in=n0, n_faces_in=0, n_verts=out.n_points, n_faces=0,
                      kind="pointcloud", duplicate_points=n_dup, vertex_map=vmap)
    if n_dup:
        log.info("%s", rep)
    return out, rep


def clean_shape(shape, *, drop_zero_area: bool = False) -> tuple:
    """:func:`clean_mesh` for a Mesh, :func:`clean_points` for a PointCloud; a TetMesh as it is (its
    constructor refused what cleaning would fix), with its connected components counted.

    Shapes are immutable, so the result is kept on the shape: the operators of one shape (the
    cotangent and the graph solve of one mesh) clean it once. When the first cleaning left no face of
    zero area (none was dropped, and none is in the result), cleaning with the other ``drop_zero_area``
    gives the same mesh and report, and that result is reused for both.
    """
    if getattr(shape, "kind", None) == "tetmesh":  # checked whole when made: nothing to clean
        from scipy.sparse.csgraph import connected_components

        e = shape.edges
        G = sp.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(shape.n_verts, shape.n_verts))
        c = int(connected_components(G, directed=False)[0])
        return shape, CleanReport(shape.name, shape.n_verts, shape.n_tets, shape.n_verts, shape.n_tets,
                                  n_components=c, kind="tetmesh")
    memo = shape.__dict__.setdefault("_cleaned", {})
    key = "points" if isinstance(shape, PointCloud) else bool(drop_zero_area)
    if key not in memo:
        other = memo.get(not key) if key != "points" else None
        if other is not None and not other[1].zero_area_faces and not _has_zero_area(other[0]):
            memo[key] = other
        else:
            memo[key] = clean_points(shape) if key == "points" else clean_mesh(shape, drop_zero_area=key)
    return memo[key]
