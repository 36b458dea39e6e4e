"""The immutable :class:`Mesh`: vertices plus triangle or polygon faces."""

from __future__ import annotations

import hashlib
from functools import cached_property
from typing import Sequence

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from ..errors import SpecdescError


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


class Mesh:
    """A surface mesh with triangle or polygon faces. Immutable: operations return a new Mesh.

    Faces are stored as one flat index array plus offsets (CSR), so quads and mixed polygons keep
    their boundary edges; :attr:`triangles` gives a fan triangulation for the cotangent operators.

    Parameters
    ----------
    verts : (n_verts, 3) array_like of float
        Vertex positions; converted to float64.
    faces : (n_faces, k) array_like of int, or sequence of sequences of int
        Faces as vertex indices, all of one size ``k >= 3`` or polygons of mixed sizes.
    name : str, optional
        Where the mesh came from (a file path, usually); used in error messages.

    Raises
    ------
    SpecdescError
        On a wrong shape, NaN/inf coordinates, no vertices, no faces, a face with fewer than 3
        vertices, non-integer or out-of-range indices; the message names ``name`` and the fault.

    Examples
    --------
    >>> from specdesc import Mesh, SpecdescError
    >>> square = Mesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2, 3]], name="square")
    >>> square
    Mesh(n_verts=4, n_faces=1 polygons, name='square')
    >>> square.triangles.tolist()  # the fan triangulation of the quad
    [[0, 1, 2], [0, 2, 3]]
    >>> try:
    ...     Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]], name="bad.off")
    ... except SpecdescError as e:
    ...     print(e)
    bad.off: face 0 has vertex index 3 out of range [0, 2]
    """

    kind = "mesh"

    def __init__(self, verts: np.ndarray, faces, *, name: str | None = None):
        self.name = name
        src = name or "mesh"
        try:
            v = np.array(verts, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise SpecdescError(f"vertices are not numeric: {exc}", src) from None
        if v.ndim != 2 or v.shape[1] != 3:
            raise SpecdescError(f"verts should have shape (n_verts, 3), shape is {v.shape}", src)
        if v.shape[0] == 0:
            raise SpecdescError("mesh has no vertices", src)
        bad = ~np.isfinite(v).all(axis=1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SpecdescError(
                f"{int(bad.sum())} vertices have NaN or infinite coordinates (first: vertex {i} = {v[i].tolist()})",
                src,
            )
        data, offsets = _faces_to_csr(faces, src)
        if data.size and (data.min() < 0 or data.max() >= v.shape[0]):
            j = int(np.flatnonzero((data < 0) | (data >= v.shape[0]))[0])
            f = int(np.searchsorted(offsets, j, side="right") - 1)
            raise SpecdescError(
                f"face {f} has vertex index {int(data[j])} out of range [0, {v.shape[0] - 1}]", src
            )
        self._verts = _readonly(v)
        self._face_data = _readonly(data)
        self._face_offsets = _readonly(offsets)

    # --- construction helpers -------------------------------------------------------------------
    @classmethod
    def _from_csr(cls, verts: np.ndarray, data: np.ndarray, offsets: np.ndarray, name: str | None) -> "Mesh":
        """Internal constructor for already-validated arrays (no copies, no checks)."""
        m = cls.__new__(cls)
        m.name = name
        m._verts = _readonly(np.ascontiguousarray(verts, dtype=np.float64))
        m._face_data = _readonly(np.ascontiguousarray(data, dtype=np.int64))
        m._face_offsets = _readonly(np.ascontiguousarray(offsets, dtype=np.int64))
        return m

    def with_verts(self, verts: np.ndarray) -> "Mesh":
        """A new Mesh with the same faces and name and new vertex positions (validated).

        Parameters
        ----------
        verts : (n_verts, 3) array_like of float
            The new positions, one row per vertex of this mesh; converted to float64.

        Returns
        -------
        Mesh
            The same faces at the new positions; this mesh is unchanged.

        Raises
        ------
        SpecdescError
            When ``verts`` does not have this mesh's shape ``(n_verts, 3)``, or holds NaN or
            infinite values.

        Examples
        --------
        >>> from specdesc.mesh.shapes import icosphere
        >>> sphere = icosphere(1)
        >>> big = sphere.with_verts(2 * sphere.verts)
        >>> big.n_faces == sphere.n_faces, round(big.area / sphere.area, 4)
        (True, 4.0)
        """
        v = np.array(verts, dtype=np.float64)
        if v.shape != self._verts.shape:
            raise SpecdescError(f"new verts have shape {v.shape}, expected {self._verts.shape}", self.name)
        if not np.isfinite(v).all():
            raise SpecdescError("new vertex positions contain NaN or infinite values", self.name)
        return Mesh._from_csr(v, self._face_data, self._face_offsets, self.name)

    def renamed(self, name: str | None) -> "Mesh":
        """The same mesh under another name (the arrays are shared, not copied).

        Parameters
        ----------
        name : str or None
            The new name (None for no name).

        Returns
        -------
        Mesh
            A mesh equal to this one (``==``, same :meth:`fingerprint`) named ``name``.

        Examples
        --------
        >>> from specdesc.mesh.shapes import icosphere
        >>> sphere = icosphere(1)
        >>> other = sphere.renamed("ball.off")
        >>> other.name, other == sphere
        ('ball.off', True)
        """
        return Mesh._from_csr(self._verts, self._face_data, self._face_offsets, name)

    def select_faces(self, keep: np.ndarray) -> "Mesh":
        """A new Mesh holding only the faces where the boolean mask ``keep`` is True.

        The vertices are all kept (those no kept face uses become unreferenced: see
        :meth:`submesh_vertices`), and the faces keep their order.

        Parameters
        ----------
        keep : (n_faces,) array_like of bool
            True for each face to keep.

        Returns
        -------
        Mesh
            The kept faces on the same vertices, with the same name. An all-False mask gives a mesh
            without faces (which the constructor would refuse).

        Examples
        --------
        >>> import numpy as np
        >>> from specdesc.mesh.shapes import icosphere
        >>> sphere = icosphere(1)
        >>> half = sphere.select_faces(np.arange(sphere.n_faces) < 40)
        >>> half.n_faces, half.n_verts, half.is_closed()
        (40, 42, False)
        """
        keep = np.asarray(keep, dtype=bool)
        sizes = self.face_sizes
        new_sizes = sizes[keep]
        offsets = np.zeros(len(new_sizes) + 1, dtype=np.int64)
        np.cumsum(new_sizes, out=offsets[1:])
        data = self._face_data[np.repeat(keep, sizes)]
        return Mesh._from_csr(self._verts, data, offsets, self.name)

    def submesh_vertices(self, keep: np.ndarray) -> tuple["Mesh", np.ndarray]:
        """Keep only the vertices in mask ``keep`` (faces must not use removed ones).

        Parameters
        ----------
        keep : (n_verts,) array_like of bool
            True for each vertex to keep; every vertex a face uses must be kept.

        Returns
        -------
        mesh : Mesh
            The kept vertices (in their order) with the faces reindexed, and the same name.
        remap : (n_verts,) int64 array
            The new index of each old vertex, -1 for a removed one.

        Raises
        ------
        SpecdescError
            When a face uses a vertex that ``keep`` removes.

        Examples
        --------
        >>> from specdesc import Mesh
        >>> m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]], [[0, 1, 2]])  # vertex 3 is unused
        >>> sub, remap = m.submesh_vertices(m.referenced())
        >>> sub.n_verts, remap.tolist()
        (3, [0, 1, 2, -1])
        """
        keep = np.asarray(keep, dtype=bool)
        remap = np.full(self.n_verts, -1, dtype=np.int64)
        remap[keep] = np.arange(int(keep.sum()))
        data = remap[self._face_data]
        if (data < 0).any():
            raise SpecdescError("cannot remove vertices that faces still use", self.name)
        return Mesh._from_csr(self._verts[keep], data, self._face_offsets, self.name), remap

    # --- data -----------------------------------------------------------------------------------
    @property
    def verts(self) -> np.ndarray:
        """(n_verts, 3) float64, read-only."""
        return self._verts

    @property
    def n_verts(self) -> int:
        """Number of vertices (referenced by a face or not)."""
        return int(self._verts.shape[0])

    @property
    def n_faces(self) -> int:
        """Number of faces (polygons count once, however many triangles they make)."""
        return int(len(self._face_offsets) - 1)

    @cached_property
    def face_sizes(self) -> np.ndarray:
        """(n_faces,) number of vertices of each face."""
        return _readonly(np.diff(self._face_offsets))

    @property
    def is_triangular(self) -> bool:
        """True when every face is a triangle (also for a mesh without faces)."""
        return bool(self.n_faces == 0 or (self.face_sizes == 3).all())

    @property
    def faces(self):
        """(n_faces, k) int64 when every face has k vertices, else a tuple of per-face index arrays."""
        sizes = self.face_sizes
        if self.n_faces and (sizes == sizes[0]).all():
            return self._face_data.reshape(-1, int(sizes[0]))
        return tuple(np.split(self._face_data, self._face_offsets[1:-1]))

    @property
    def face_data(self) -> np.ndarray:
        """Flat vertex indices of all faces (CSR data); see :attr:`face_offsets`."""
        return self._face_data

    @property
    def face_offsets(self) -> np.ndarray:
        """(n_faces + 1,) offsets of each face in :attr:`face_data`."""
        return self._face_offsets

    @cached_property
    def triangles(self) -> np.ndarray:
        """(n_tris, 3) int64 fan triangulation of every face (triangles unchanged)."""
        if self.is_triangular:
            return _readonly(self._face_data.reshape(-1, 3).copy())
        sizes = self.face_sizes
        starts = self._face_offsets[:-1]
        n_tri = sizes - 2
        face_of_tri = np.repeat(np.arange(self.n_faces), n_tri)
        # position of each triangle inside its face's fan: 0 .. size-3
        local = np.arange(int(n_tri.sum())) - np.repeat(np.cumsum(n_tri) - n_tri, n_tri)
        s = starts[face_of_tri]
        tris = np.stack(
            [self._face_data[s], self._face_data[s + local + 1], self._face_data[s + local + 2]], axis=1
        )
        return _readonly(tris)

    @cached_property
    def edges(self) -> np.ndarray:
        """(n_edges, 2) unique undirected edges (i < j) of the face boundaries (polygon sides only)."""
        d = self._face_data
        if d.size == 0:
            return _readonly(np.zeros((0, 2), dtype=np.int64))
        nxt = np.arange(1, d.size + 1)
        ends = self._face_offsets[1:] - 1
        nxt[ends] = self._face_offsets[:-1]  # close each polygon
        a, b = d, d[nxt]
        e = np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1)
        e = e[e[:, 0] != e[:, 1]]
        return _readonly(unique_rows(e, self.n_verts))

    def adjacency(self) -> sp.csr_matrix:
        """The symmetric 0/1 vertex adjacency matrix of :attr:`edges` (polygon sides, no diagonals).

        Returns
        -------
        (n_verts, n_verts) scipy.sparse.csr_matrix of int8
            1 at ``(i, j)`` and ``(j, i)`` for every edge ``(i, j)``, 0 elsewhere (the diagonal too).

        Examples
        --------
        >>> from specdesc import Mesh
        >>> square = Mesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2, 3]])
        >>> square.adjacency().toarray().tolist()  # the quad's four sides; its fan diagonal is no edge
        [[0, 1, 0, 1], [1, 0, 1, 0], [0, 1, 0, 1], [1, 0, 1, 0]]
        """
        e = self.edges
        n = self.n_verts
        ones = np.ones(len(e), dtype=np.int8)
        a = sp.coo_matrix((ones, (e[:, 0], e[:, 1])), shape=(n, n))
        return (a + a.T).tocsr()

    def components(self) -> tuple[int, np.ndarray]:
        """The connected components of the edge graph; an isolated vertex is its own component.

        Returns
        -------
        n_components : int
            How many components there are.
        labels : (n_verts,) int array
            The component of each vertex, from 0 to ``n_components - 1``.

        Examples
        --------
        >>> from specdesc.mesh.shapes import disjoint_union, icosphere
        >>> two = disjoint_union(icosphere(1), icosphere(0))  # 42 + 12 vertices
        >>> n, labels = two.components()
        >>> n, labels.tolist().count(0), labels.tolist().count(1)
        (2, 42, 12)
        """
        if "edges" in self.__dict__:  # already made: its graph is the smaller one
            g = self.adjacency()
        else:  # each polygon's vertices linked to its first (the same components), without sorting edges
            d, o = self._face_data, self._face_offsets
            first = np.repeat(d[o[:-1]], np.diff(o))
            g = sp.coo_matrix((np.ones(d.size, dtype=np.int8), (first, d)), shape=(self.n_verts,) * 2).tocsr()
        n, labels = connected_components(g, directed=False)
        return int(n), labels

    def referenced(self) -> np.ndarray:
        """Which vertices at least one face uses.

        Returns
        -------
        (n_verts,) bool array
            True for each vertex some face uses, False for an unreferenced (isolated) one.

        Examples
        --------
        >>> from specdesc import Mesh
        >>> m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]], [[0, 1, 2]])
        >>> m.referenced().tolist()
        [True, True, True, False]
        """
        used = np.zeros(self.n_verts, dtype=bool)
        used[self._face_data] = True
        return used

    # --- geometry -------------------------------------------------------------------------------
    def triangle_areas(self) -> np.ndarray:
        """The area of each triangle of :attr:`triangles` (read-only, computed once).

        Returns
        -------
        (n_tris,) float64 array
            Half the norm of each triangle's edge cross product, in the order of :attr:`triangles`.

        Examples
        --------
        >>> from specdesc import Mesh
        >>> square = Mesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2, 3]])
        >>> square.triangle_areas().tolist()  # the two triangles of the quad's fan
        [0.5, 0.5]
        """
        return self._triangle_areas

    @cached_property
    def _triangle_areas(self) -> np.ndarray:
        v, t = self._verts, self.triangles
        cr = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
        return _readonly(0.5 * np.linalg.norm(cr, axis=1))

    @property
    def area(self) -> float:
        """Total surface area (of the fan triangulation)."""
        return float(self.triangle_areas().sum())

    @property
    def bbox_diagonal(self) -> float:
        """Length of the diagonal of the axis-aligned bounding box of all vertices (unreferenced ones too)."""
        return float(np.linalg.norm(self._verts.max(axis=0) - self._verts.min(axis=0)))

    def is_closed(self) -> bool:
        """Whether the mesh has no boundary: every edge of the triangulation is shared by exactly two
        triangles (computed once).

        The orientation of the triangles is not checked, nor is it required that the mesh be one piece.

        Returns
        -------
        bool
            True when every edge of :attr:`triangles` is used by exactly two triangles; False when
            one is used once (a boundary) or more than twice (non-manifold), or there are no faces.

        Examples
        --------
        >>> import numpy as np
        >>> from specdesc.mesh.shapes import icosphere
        >>> sphere = icosphere(1)
        >>> sphere.is_closed(), sphere.select_faces(np.arange(sphere.n_faces) > 0).is_closed()
        (True, False)
        """
        return self._closed

    @cached_property
    def _closed(self) -> bool:
        t = self.triangles
        if len(t) == 0:
            return False
        # how many triangles use each side, summed by the sparse format (a counting sort, not a sort)
        e = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
        n = self.n_verts
        uses = sp.coo_matrix((np.ones(len(e), dtype=np.int32), (e[:, 0], e[:, 1])), shape=(n, n)).tocsr()
        return bool((uses.data == 2).all())

    def volume(self) -> float:
        """Enclosed volume (absolute value of the signed volume) of a closed mesh; NaN if not closed.

        The signed volume is the sum of the signed volumes of the tetrahedra joining each triangle
        of :attr:`triangles` to the vertices' centroid, which is the enclosed volume only when the
        triangles are consistently oriented (this is not checked).

        Returns
        -------
        float
            The volume in the mesh's units cubed, or NaN when :meth:`is_closed` is False.

        Examples
        --------
        >>> import math
        >>> from specdesc.mesh.shapes import icosphere
        >>> round(icosphere(1).volume(), 4), round(icosphere(3).volume() / (4 * math.pi / 3), 3)
        (3.6587, 0.991)
        """
        return self._volume

    @cached_property
    def _volume(self) -> float:
        if not self.is_closed():
            return float("nan")
        v, t = self._verts, self.triangles
        c = v.mean(axis=0)  # shift for accuracy; the signed volume of a closed mesh does not depend on it
        a, b, d = v[t[:, 0]] - c, v[t[:, 1]] - c, v[t[:, 2]] - c
        return float(abs(np.einsum("ij,ij->i", a, np.cross(b, d)).sum() / 6.0))

    # --- identity -------------------------------------------------------------------------------
    def fingerprint(self) -> str:
        """SHA-256 of the vertex and face arrays; equal meshes have equal fingerprints.

        The name is not part of it (as it is not of ``==``).

        Returns
        -------
        str
            The 64-character hexadecimal digest.

        Examples
        --------
        >>> from specdesc.mesh.shapes import icosphere
        >>> fp = icosphere(1).fingerprint()
        >>> len(fp), fp == icosphere(1).renamed("copy").fingerprint(), fp == icosphere(2).fingerprint()
        (64, True, False)
        """
        h = hashlib.sha256()
        h.update(np.asarray(self._verts.shape, dtype=np.int64).tobytes())
        h.update(self._verts.tobytes())
        h.update(self._face_offsets.tobytes())
        h.update(self._face_data.tobytes())
        return h.hexdigest()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Mesh):
            return NotImplemented
        return (
            np.array_equal(self._verts, other._verts)
            and np.array_equal(self._face_offsets, other._face_offsets)
            and np.array_equal(self._face_data, other._face_data)
        )

    __hash__ = None  # compared by content; hash the arrays explicitly with fingerprint()

    def __getstate__(self):
        return {"name": self.name, "v": self._verts, "d": self._face_data, "o": self._face_offsets}

    def __setstate__(self, state):
        self.name = state["name"]
        self._verts = _readonly(np.array(state["v"]))
        self._face_data = _readonly(np.array(state["d"]))
        self._face_offsets = _readonly(np.array(state["o"]))

    def __repr__(self) -> str:
        kind = "triangles" if self.is_triangular else "polygons"
        nm = f", name={self.name!r}" if self.name else ""
        return f"Mesh(n_verts={self.n_verts}, n_faces={self.n_faces} {kind}{nm})"


def vertex_normals(mesh: Mesh) -> np.ndarray:
    """(n_verts, 3) unit area-weighted vertex normals (the sum of the incident triangles' normals
    times their areas), zero at vertices no face uses."""
    v, t = mesh.verts, mesh.triangles
    fn = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])  # length = 2 * area: area weighting
    n = np.zeros_like(v)
    for j in range(3):
        np.add.at(n, t[:, j], fn)
    norm = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, norm, out=np.zeros_like(n), where=norm > 0)


def edge_use(tris: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The three sides of every triangle as sorted pairs ``(3 F, 2)``, the index of each side's edge
    among the distinct ones, and how many triangles use each distinct edge (1: a boundary edge)."""
    e = np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), axis=1)
    _, inv, counts = np.unique(e[:, 0] * int(n) + e[:, 1], return_inverse=True, return_counts=True)
    return e, inv, counts


def unique_rows(rows: np.ndarray, n: int, return_index: bool = False):
    """Unique rows of a non-negative int array with entries < ``n``, in lexicographic order.

    Encodes each row as one integer when that fits in int64 (much faster than ``np.unique(axis=0)``).
    """
    k = rows.shape[1]
    if rows.shape[0] and float(n) ** k < 2.0**62:
        key = np.zeros(rows.shape[0], dtype=np.int64)
        for j in range(k):
            key = key * n + rows[:, j]
        _, idx = np.unique(key, return_index=True)
        return (rows[idx], idx) if return_index else rows[idx]
    out = np.unique(rows, axis=0, return_index=return_index)
    return out


def _faces_to_csr(faces, src: str) -> tuple[np.ndarray, np.ndarray]:
    """Faces (2-D array or ragged sequence) -> (flat int64 indices, int64 offsets)."""
    if isinstance(faces, np.ndarray) and faces.dtype != object:
        f = faces
        if f.ndim != 2:
            raise SpecdescError(f"faces should have shape (n_faces, k), shape is {f.shape}", src)
        if not np.issubdtype(f.dtype, np.integer):
            if f.size and not np.all(np.mod(f, 1) == 0):
                raise SpecdescError("face indices must be integers", src)
        f = f.astype(np.int64)
        if f.shape[0] == 0:
            raise SpecdescError("mesh has no faces", src)
        if f.shape[1] < 3:
            raise SpecdescError(f"faces need at least 3 vertices, got {f.shape[1]}", src)
        return f.reshape(-1).copy(), np.arange(0, f.size + 1, f.shape[1], dtype=np.int64)
    polys: Sequence = list(faces)
    if len(polys) == 0:
        raise SpecdescError("mesh has no faces", src)
    sizes = np.fromiter((len(p) for p in polys), dtype=np.int64, count=len(polys))
    if (sizes < 3).any():
        i = int(np.flatnonzero(sizes < 3)[0])
        raise SpecdescError(f"face {i} has {int(sizes[i])} vertices; faces need at least 3", src)
    try:
        data = np.concatenate([np.asarray(p) for p in polys])
    except (TypeError, ValueError) as exc:
        raise SpecdescError(f"faces are not index lists: {exc}", src) from None
    if not np.issubdtype(data.dtype, np.integer):
        if not np.all(np.mod(data, 1) == 0):
            raise SpecdescError("face indices must be integers", src)
    offsets = np.zeros(len(sizes) + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    return data.astype(np.int64), offsets
