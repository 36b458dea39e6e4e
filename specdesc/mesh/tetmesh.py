"""The immutable :class:`TetMesh`: a solid as linear tetrahedra, and its readers (Gmsh, VTK, Medit).

A tetrahedral mesh is the third kind of shape next to :class:`~specdesc.mesh.Mesh` (a surface) and
:class:`~specdesc.mesh.PointCloud`: the ``volume`` operator assembles the Laplacian of the solid on it
(Reuter, Wolter and Peinecke's Shape-DNA of a body). It is read from a file (:func:`read_tetmesh`) or
made from a closed surface by :func:`specdesc.mesh.tetrahedralize.tetrahedralize`.
"""

from __future__ import annotations

import hashlib
import os
from functools import cached_property
from pathlib import Path

import numpy as np

from ..errors import SpecdescError

#: file suffixes read as tetrahedral meshes (through meshio)
TET_SUFFIXES = (".msh", ".vtk", ".vtu", ".mesh")
#: the four faces of a tetrahedron (a, b, c, d), each listed so that it is outward for a positive one, and
#: the vertex each is opposite
_FACES = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


def signed_volumes(verts: np.ndarray, tets: np.ndarray) -> np.ndarray:
    """(m,) signed volume of every tetrahedron: ``det[b - a, c - a, d - a] / 6``.

    Parameters
    ----------
    verts : (n, 3) float array
    tets : (m, 4) int array

    Returns
    -------
    (m,) float array
        Positive for a tetrahedron whose fourth vertex lies on the side of ``(a, b, c)`` that the
        right-hand rule of ``a -> b -> c`` points to.

    Examples
    --------
    >>> import numpy as np
    >>> unit = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> signed_volumes(unit, np.array([[0, 1, 2, 3], [1, 0, 2, 3]])).round(4).tolist()
    [0.1667, -0.1667]
    """
    p = verts[tets]
    a, b, c = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]
    return np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0


class TetMesh:
    """A solid in 3-D as linear tetrahedra. Immutable, like :class:`~specdesc.mesh.Mesh`.

    Every tetrahedron is stored positively oriented (two of its vertices swapped where the input had it
    negative), so that its volume and its boundary's outward normals need no sign bookkeeping.

    Parameters
    ----------
    verts : (n, 3) array_like of float
        Vertex positions, converted to float64.
    tets : (m, 4) array_like of int
        Vertex indices of every tetrahedron.
    name : str, optional
        Where the mesh came from (a file path, usually); named in error messages.

    Raises
    ------
    SpecdescError
        On a wrong shape, NaN or infinite coordinates, no tetrahedra, an index out of range, a repeated
        vertex in a tetrahedron, a tetrahedron of zero volume, or a vertex that no tetrahedron uses (its
        row of the mass matrix would be zero); the message names ``name`` and the first offender.

    Examples
    --------
    >>> from specdesc.mesh.tetmesh import TetMesh
    >>> cube = TetMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]],
    ...                [[0, 1, 2, 3], [1, 2, 3, 4]], name="two")
    >>> cube, round(cube.volume, 4), cube.boundary_faces.shape
    (TetMesh(n_verts=5, n_tets=2, name='two'), 0.5, (6, 3))
    """

    kind = "tetmesh"

    def __init__(self, verts, tets, *, name: str | None = None):
        self.name = name
        src = name or "tetrahedral mesh"
        try:
            v = np.array(verts, dtype=np.float64)
            t = np.array(tets)
        except (TypeError, ValueError) as exc:
            raise SpecdescError(f"vertices or tetrahedra are not numeric: {exc}", src) from None
        if v.ndim != 2 or v.shape[1] != 3:
            raise SpecdescError(f"vertices should have shape (n_verts, 3), shape is {v.shape}", src)
        bad = ~np.isfinite(v).all(axis=1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SpecdescError(f"{int(bad.sum())} vertices have NaN or infinite coordinates (first: vertex {i})", src)
        if t.size == 0:
            raise SpecdescError("the mesh has no tetrahedra", src)
        if t.ndim != 2 or t.shape[1] != 4 or not np.issubdtype(t.dtype, np.integer):
            raise SpecdescError(f"tetrahedra should be an (n_tets, 4) integer array, got {t.dtype} {t.shape}", src)
        t = t.astype(np.int64)
        n = v.shape[0]
        out = (t < 0) | (t >= n)
        if out.any():
            i = int(np.flatnonzero(out.any(axis=1))[0])
            raise SpecdescError(f"tetrahedron {i} refers to vertex {int(t[i][out[i]][0])}, but there are {n}", src)
        s = np.sort(t, axis=1)
        rep = (s[:, 1:] == s[:, :-1]).any(axis=1)
        if rep.any():
            i = int(np.flatnonzero(rep)[0])
            raise SpecdescError(f"{int(rep.sum())} tetrahedra repeat a vertex (first: tetrahedron {i} = "
                                f"{t[i].tolist()})", src)
        used = np.zeros(n, dtype=bool)
        used[t.ravel()] = True
        if not used.all():
            raise SpecdescError(f"{int((~used).sum())} vertices are used by no tetrahedron (first: vertex "
                                f"{int(np.flatnonzero(~used)[0])}); read_tetmesh drops such vertices", src)
        vol = signed_volumes(v, t)
        scale = float(np.ptp(v, axis=0).max()) ** 3
        flat = np.abs(vol) <= 1e-14 * max(scale, np.finfo(float).tiny)
        if flat.any():
            i = int(np.flatnonzero(flat)[0])
            raise SpecdescError(f"{int(flat.sum())} tetrahedra have zero volume (first: tetrahedron {i} = "
                                f"{t[i].tolist()})", src)
        neg = vol < 0
        t[neg] = t[neg][:, [1, 0, 2, 3]]
        self._verts = _readonly(v)
        self._tets = _readonly(t)
        self._volumes = _readonly(np.abs(vol))

    # --- data -----------------------------------------------------------------------------------
    @property
    def verts(self) -> np.ndarray:
        """(n_verts, 3) float64 vertex positions, read-only."""
        return self._verts

    @property
    def tets(self) -> np.ndarray:
        """(n_tets, 4) int64 vertex indices, each tetrahedron positively oriented; read-only."""
        return self._tets

    @property
    def n_verts(self) -> int:
        """Number of vertices."""
        return int(self._verts.shape[0])

    @property
    def n_tets(self) -> int:
        """Number of tetrahedra."""
        return int(self._tets.shape[0])

    @property
    def volumes(self) -> np.ndarray:
        """(n_tets,) volume of every tetrahedron (positive), read-only."""
        return self._volumes

    @property
    def volume(self) -> float:
        """The solid's volume: the sum of its tetrahedra's."""
        return float(self._volumes.sum())

    @property
    def bbox_diagonal(self) -> float:
        """Length of the diagonal of the vertices' axis-aligned bounding box."""
        return float(np.linalg.norm(self._verts.max(axis=0) - self._verts.min(axis=0)))

    @cached_property
    def boundary_faces(self) -> np.ndarray:
        """(k, 3) triangles used by one tetrahedron only, oriented with outward normals (found once: the
        Dirichlet problem, the spectrum's area and ``boundary()`` all read them); read-only."""
        f = self._tets[:, _FACES].reshape(-1, 3)
        key = np.sort(f, axis=1)
        _, inv, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
        return _readonly(f[counts[inv.ravel()] == 1])

    @property
    def boundary_vertices(self) -> np.ndarray:
        """Sorted indices of the vertices on the boundary surface."""
        return np.unique(self.boundary_faces)

    @property
    def edges(self) -> np.ndarray:
        """(n_edges, 2) unique undirected edges (i < j) of the tetrahedra."""
        pairs = self._tets[:, [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]].reshape(-1, 2)
        return np.unique(np.sort(pairs, axis=1), axis=0)

    def boundary(self):
        """The boundary surface as a :class:`~specdesc.mesh.Mesh` on the boundary's own vertices.

        Returns
        -------
        Mesh
            Its triangles oriented outward, its vertices renumbered (``boundary_vertices`` in order).

        Examples
        --------
        >>> from specdesc.mesh.tetmesh import TetMesh
        >>> tet = TetMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2, 3]])
        >>> surface = tet.boundary()
        >>> surface.n_verts, surface.n_faces, surface.is_closed()
        (4, 4, True)
        """
        from .core import Mesh

        f = self.boundary_faces
        keep = np.unique(f)
        remap = np.full(self.n_verts, -1, dtype=np.int64)
        remap[keep] = np.arange(len(keep))
        return Mesh(self._verts[keep], remap[f], name=self.name)

    def quality(self) -> dict[str, float]:
        """Element quality: the worst and median dihedral angle and radius ratio.

        The radius ratio is ``3 r / R`` (inscribed over circumscribed radius, 1 for the regular
        tetrahedron, 0 for a flat one); dihedral angles are in degrees (70.53 for the regular one).

        Returns
        -------
        dict
            ``min_dihedral``, ``max_dihedral``, ``min_radius_ratio``, ``median_radius_ratio``.

        Examples
        --------
        >>> import numpy as np
        >>> from specdesc.mesh.tetmesh import TetMesh
        >>> regular = TetMesh([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], [[0, 1, 2, 3]])
        >>> {k: round(v, 2) for k, v in regular.quality().items()}
        {'min_dihedral': 70.53, 'max_dihedral': 70.53, 'min_radius_ratio': 1.0, 'median_radius_ratio': 1.0}
        """
        p = self._verts[self._tets]
        # outward face normals (face i opposite vertex i), their areas
        tri = p[:, _FACES]  # (m, 4, 3, 3)
        n = np.cross(tri[:, :, 1] - tri[:, :, 0], tri[:, :, 2] - tri[:, :, 0])
        areas = 0.5 * np.linalg.norm(n, axis=2)
        u = n / np.maximum(2.0 * areas[:, :, None], np.finfo(float).tiny)
        # the edge (i, j) is shared by the faces opposite the two other vertices k, l
        pairs = [(2, 3), (1, 3), (1, 2), (0, 3), (0, 2), (0, 1)]
        cos = np.stack([np.einsum("ij,ij->i", u[:, k], u[:, l]) for k, l in pairs], axis=1)
        dihedral = np.degrees(np.pi - np.arccos(np.clip(cos, -1.0, 1.0)))
        V = self._volumes
        r_in = 3.0 * V / areas.sum(axis=1)
        a, b, c = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]
        num = ((a * a).sum(1)[:, None] * np.cross(b, c) + (b * b).sum(1)[:, None] * np.cross(c, a)
               + (c * c).sum(1)[:, None] * np.cross(a, b))
        R = np.linalg.norm(num, axis=1) / (12.0 * V)
        ratio = 3.0 * r_in / R
        return {"min_dihedral": float(dihedral.min()), "max_dihedral": float(dihedral.max()),
                "min_radius_ratio": float(ratio.min()), "median_radius_ratio": float(np.median(ratio))}

    def with_verts(self, verts, name: str | None = None) -> TetMesh:
        """The same tetrahedra on new vertex positions (a moved, scaled or rotated solid).

        Parameters
        ----------
        verts : (n_verts, 3) array_like of float
        name : str, optional
            Default: this mesh's name.

        Returns
        -------
        TetMesh

        Raises
        ------
        SpecdescError
            On another number of vertices, or a tetrahedron that the move makes flat.

        Examples
        --------
        >>> from specdesc.mesh.tetmesh import TetMesh
        >>> tet = TetMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2, 3]])
        >>> round(tet.with_verts(2 * tet.verts).volume / tet.volume, 6)
        8.0
        """
        v = np.asarray(verts, dtype=np.float64)
        if v.shape != self._verts.shape:
            raise SpecdescError(f"{v.shape[0]} vertices for a mesh of {self.n_verts}", name or self.name)
        return TetMesh(v, self._tets, name=self.name if name is None else name)

    def fingerprint(self) -> str:
        """A digest of the vertices and tetrahedra (the cache keys' identity of this solid).

        Returns
        -------
        str
            32 hexadecimal characters.

        Examples
        --------
        >>> from specdesc.mesh.tetmesh import TetMesh
        >>> tet = TetMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2, 3]])
        >>> len(tet.fingerprint()), tet.fingerprint() == tet.with_verts(tet.verts).fingerprint()
        (32, True)
        """
        h = hashlib.sha256(b"tetmesh1")
        h.update(np.ascontiguousarray(self._verts).tobytes())
        h.update(np.ascontiguousarray(self._tets).tobytes())
        return h.hexdigest()[:32]

    def __repr__(self) -> str:
        nm = f", name={os.path.basename(self.name)!r}" if self.name else ""
        return f"TetMesh(n_verts={self.n_verts}, n_tets={self.n_tets}{nm})"


def read_tetmesh(path) -> TetMesh:
    """A tetrahedral mesh from a Gmsh ``.msh``, VTK ``.vtk``/``.vtu`` or Medit ``.mesh`` file (through meshio).

    Only the linear tetrahedra are read (``tetra`` cells of every block); points that no tetrahedron uses
    (a Gmsh file's geometry nodes, say) are dropped and the rest renumbered in order.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    TetMesh
        Named by ``path``.

    Raises
    ------
    SpecdescError
        The file is missing or unreadable, meshio is not installed (with the command that installs it),
        the suffix is not one of :data:`TET_SUFFIXES`, or the file holds no tetrahedra (naming the
        cell types it has); and every refusal of :class:`TetMesh`.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from specdesc.mesh.tetmesh import read_tetmesh
    >>> text = '''MeshVersionFormatted 1
    ... Dimension 3
    ... Vertices
    ... 4
    ... 0 0 0 0
    ... 1 0 0 0
    ... 0 1 0 0
    ... 0 0 1 0
    ... Tetrahedra
    ... 1
    ... 1 2 3 4 0
    ... End
    ... '''
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = pathlib.Path(d) / "tet.mesh"
    ...     _ = p.write_text(text)
    ...     tet = read_tetmesh(p)
    >>> tet.n_verts, tet.n_tets, round(tet.volume, 4)
    (4, 1, 0.1667)
    """
    p = Path(path)
    src = str(p)
    if p.suffix.lower() not in TET_SUFFIXES:
        raise SpecdescError(f"not a tetrahedral mesh format ({p.suffix or 'no suffix'}); read: "
                            f"{', '.join(TET_SUFFIXES)}", src)
    if not p.is_file():
        raise SpecdescError("no such file", src)
    try:
        import meshio
    except ImportError:
        raise SpecdescError("reading tetrahedral meshes needs meshio: pip install 'specdesc[volume]'", src) from None
    try:
        m = meshio.read(p)
    except Exception as exc:  # meshio raises many kinds (ReadError, ValueError, KeyError, UnicodeError...)
        raise SpecdescError(f"unreadable {p.suffix} file: {type(exc).__name__}: {exc}", src) from None
    blocks = [np.asarray(c.data) for c in m.cells if c.type == "tetra"]
    if not blocks:
        kinds = sorted({c.type for c in m.cells}) or ["none"]
        raise SpecdescError(f"no linear tetrahedra in the file (its cells: {', '.join(kinds)})", src)
    t = np.vstack(blocks).astype(np.int64)
    pts = np.asarray(m.points, dtype=np.float64)
    if pts.ndim == 2 and pts.shape[1] == 2:
        raise SpecdescError("the file's points are 2-D; a solid needs 3-D points", src)
    if t.min() < 0 or t.max() >= len(pts):
        raise SpecdescError(f"a tetrahedron refers to point {int(t.max())}, but there are {len(pts)}", src)
    used = np.unique(t)
    remap = np.full(len(pts), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return TetMesh(pts[used], remap[t], name=src)


def write_tetmesh(tet: TetMesh, path) -> Path:
    """Write a tetrahedral mesh as ``.msh``, ``.vtk``, ``.vtu`` or ``.mesh`` (chosen by the suffix, through meshio).

    Parameters
    ----------
    tet : TetMesh
    path : str or os.PathLike

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    SpecdescError
        An unknown suffix, or meshio missing.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from specdesc.mesh.tetmesh import TetMesh, read_tetmesh, write_tetmesh
    >>> tet = TetMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2, 3]])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     back = read_tetmesh(write_tetmesh(tet, pathlib.Path(d) / "tet.vtu"))
    >>> back.fingerprint() == tet.fingerprint()
    True
    """
    p = Path(path)
    if p.suffix.lower() not in TET_SUFFIXES:
        raise SpecdescError(f"not a tetrahedral mesh format ({p.suffix or 'no suffix'}); write: "
                            f"{', '.join(TET_SUFFIXES)}", str(p))
    try:
        import meshio
    except ImportError:
        raise SpecdescError("writing tetrahedral meshes needs meshio: pip install 'specdesc[volume]'", str(p)) from None
    kw = {"file_format": "gmsh22", "binary": False} if p.suffix.lower() == ".msh" else {}
    meshio.write(p, meshio.Mesh(np.asarray(tet.verts), [("tetra", np.asarray(tet.tets))]), **kw)
    return p
