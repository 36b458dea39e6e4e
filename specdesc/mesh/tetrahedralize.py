"""The solid a surface bounds, as linear tetrahedra: a cut lattice, TetGen or fTetWild, cached like a kept mesh.

Three meshers:

* ``lattice`` (:mod:`specdesc.mesh.stuffing`, needs only libigl): a lattice of congruent tetrahedra
  cut along the surface, inside being where the surface's generalized winding number exceeds 1/2. It
  takes surfaces with holes and self-intersections (TOSCA's), and its boundary is the surface to second
  order in the lattice spacing (``edge_length`` times the surface's mean edge length), parts thinner
  than the spacing excepted.

Two install from wheels (``pip install 'specdesc[volume]'``):

* ``tetgen`` (Si's TetGen through the ``tetgen`` package; TetGen itself is AGPL-3.0): a constrained
  Delaunay tetrahedralization with quality refinement (radius-edge ratio at most ``1.5``, dihedral
  angles at least 10 degrees) that keeps the input surface as the boundary; fast, but it needs a clean
  closed surface and refuses one that intersects itself;
* ``ftetwild`` (Hu et al.'s fTetWild through ``pytetwild``, MPL-2.0): an envelope-based mesher built to
  survive imperfect input (self-intersections, small gaps), which re-meshes the boundary within
  ``1e-3`` of the bounding-box diagonal; about 30x slower.

The element size follows the surface: the target edge length is ``edge_length`` times the surface's mean
edge length (TetGen: a maximum volume of a regular tetrahedron of that edge).
"""

from __future__ import annotations

import contextlib
import importlib.machinery
import importlib.util
import logging
import os
import tempfile
from pathlib import Path

import numpy as np

from ..errors import SpecdescError
from ..store import NpzStore, cache_root, store_key
from .core import Mesh, edge_use
from .tetmesh import TetMesh

log = logging.getLogger(__name__)

MESHERS = ("lattice", "tetgen", "ftetwild")
#: bump when what a cached tetrahedralization holds (or how it is made) changes
TET_CACHE_VERSION = 2
#: TetGen's quality bounds: radius-edge ratio (its ``-q``) and the smallest dihedral angle, degrees
TETGEN_MINRATIO = 1.5
TETGEN_MINDIHEDRAL = 10.0
#: the lattice mesher halves its spacing at most this many times while its solid has fewer vertices than
#: LATTICE_MIN_VERTS (or none): enough for the first few dozen eigenvalues of a thin shape's solid
LATTICE_REFINEMENTS = 3
LATTICE_MIN_VERTS = 1000
#: fTetWild's envelope, relative to the bounding-box diagonal (its default)
FTETWILD_EPSILON = 1e-3


def default_tet_cache_dir() -> Path:
    """Where tetrahedralizations are kept: ``cache_root() / "tetmeshes"``.

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> default_tet_cache_dir().name
    'tetmeshes'
    """
    return cache_root() / "tetmeshes"


def closed_surface_problem(mesh: Mesh) -> str | None:
    """Why ``mesh`` does not bound a solid, in one line, or None when it is closed and manifold.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    str or None
        The open boundary edges (holes) or the edges shared by more than two triangles, counted.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> sphere = icosphere(1)
    >>> closed_surface_problem(sphere) is None
    True
    >>> import numpy as np
    >>> print(closed_surface_problem(sphere.select_faces(np.arange(sphere.n_faces) > 0)))  # one triangle cut
    3 open boundary edges (the surface has holes)
    """
    _, _, counts = edge_use(np.asarray(mesh.triangles), mesh.n_verts)
    open_ = int((counts == 1).sum())
    many = int((counts > 2).sum())
    parts = []
    if open_:
        parts.append(f"{open_} open boundary edges (the surface has holes)")
    if many:
        parts.append(f"{many} edges shared by more than two triangles (non-manifold)")
    return "; ".join(parts) or None


def mean_edge_length(mesh: Mesh) -> float:
    """The mean length of the surface's edges.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    float

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> round(mean_edge_length(icosphere(2)), 4)
    0.2993
    """
    e = mesh.edges
    return float(np.linalg.norm(mesh.verts[e[:, 0]] - mesh.verts[e[:, 1]], axis=1).mean())


def tetrahedralize(mesh: Mesh, *, edge_length: float = 2.0, mesher: str = "lattice", cache: bool | str | Path = True
                   ) -> TetMesh:
    """The solid that the surface ``mesh`` bounds, as linear tetrahedra.

    Parameters
    ----------
    mesh : Mesh
        A triangle surface: closed (watertight) and manifold for ``tetgen``; ``lattice`` and ``ftetwild``
        also take surfaces with holes or self-intersections.
    edge_length : float, default 2.0
        The element size, relative to the surface's mean edge length: ``lattice``'s spacing (the edge of
        its cubes, six tetrahedra each), TetGen's and fTetWild's target edge length. Halving it gives
        about eight times as many vertices.
    mesher : {"lattice", "tetgen", "ftetwild"}, default "lattice"
        See the module's notes: the lattice needs no clean input and only libigl; TetGen keeps the
        surface as the boundary and needs it clean; fTetWild repairs, slowly.
    cache : bool or path, default True
        Keep the result (True: in :func:`default_tet_cache_dir`; a folder; False: never), keyed by the
        surface's fingerprint, the mesher and the size.

    Returns
    -------
    TetMesh
        Named after the surface.

    Raises
    ------
    SpecdescError
        The surface is open or non-manifold (``tetgen``; the message counts the offending edges and
        names the remedy), TetGen finds it self-intersecting (remedy: ``mesher="lattice"``), the lattice
        finds nothing inside at this size, the mesher is not installed (with the install command) or it
        fails.

    References
    ----------
    .. [1] H. Si, "TetGen, a Delaunay-based quality tetrahedral mesh generator", ACM Transactions on
       Mathematical Software 41(2), 2015.
    .. [2] Y. Hu, T. Schneider, B. Wang, D. Zorin and D. Panozzo, "Fast Tetrahedral Meshing in the Wild",
       ACM Transactions on Graphics 39(4), 2020.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> ball = tetrahedralize(icosphere(2), mesher="tetgen", edge_length=1.0, cache=False)
    >>> ball.n_verts > 162, round(ball.volume, 2)  # the inscribed polyhedron's volume (the ball's: 4.19)
    (True, 4.05)
    >>> holed = icosphere(3).select_faces(np.arange(1280) > 0)  # one triangle missing: TetGen refuses it
    >>> round(tetrahedralize(holed, edge_length=1.0, cache=False).volume, 2)  # filled across the hole
    4.1
    """
    if mesher not in MESHERS:
        raise SpecdescError(f"unknown mesher {mesher!r}; choose {' or '.join(MESHERS)}", mesh.name)
    edge_length = float(edge_length)
    if not edge_length > 0:
        raise SpecdescError(f"edge_length must be positive, got {edge_length}", mesh.name)
    store = None
    if cache is not False and cache is not None:
        store = NpzStore(default_tet_cache_dir() if cache is True else Path(cache), "tetrahedral mesh")
    key = store_key(TET_CACHE_VERSION, mesh=mesh.fingerprint(), mesher=mesher, edge_length=edge_length)
    if store is not None:
        hit = store.read(key, lambda meta, z: TetMesh(z["verts"], z["tets"], name=mesh.name))
        if hit is not None:
            return hit
    out = _mesh(mesh, edge_length, mesher)
    if store is not None:
        store.write(key, {"source": mesh.name, "mesher": mesher, "edge_length": edge_length},
                    verts=out.verts, tets=out.tets)
    return out


def _mesh(mesh: Mesh, edge_length: float, mesher: str) -> TetMesh:
    src = mesh.name or "mesh"
    if not mesh.is_triangular:
        mesh = Mesh(mesh.verts, mesh.triangles, name=mesh.name)
    if mesher == "lattice":
        problem = closed_surface_problem(mesh)
        if problem:
            log.info("%s: %s; the lattice mesher fills where the winding number exceeds 1/2", src, problem)
        return TetMesh(*_lattice(mesh, edge_length * mean_edge_length(mesh), src), name=mesh.name)
    problem = closed_surface_problem(mesh)
    if problem and mesher == "tetgen":
        raise SpecdescError(f"the surface does not bound a solid: {problem}; use mesher='lattice' (the default) "
                            "or 'ftetwild', which fill such surfaces, or close it first (for example pymeshlab's "
                            "meshing_close_holes and meshing_repair_non_manifold_edges)", src)
    V = np.array(mesh.verts, dtype=np.float64, order="C")
    F = np.array(mesh.triangles, dtype=np.int32, order="C")
    L = edge_length * mean_edge_length(mesh)
    with _scratch_dir():  # both meshers leave files in the working folder (_skipped.face, __tracked_surface.stl)
        if mesher == "tetgen":
            v, t = _tetgen(V, F, L, src)
        else:
            if problem:
                log.info("%s: %s; fTetWild meshes the solid it encloses within its envelope", src, problem)
            v, t = _ftetwild(V, F, L, src)
    t = np.asarray(t, dtype=np.int64)
    used = np.unique(t)
    if len(used) < len(v):  # drop vertices no tetrahedron uses (a mesher's leftovers)
        remap = np.full(len(v), -1, dtype=np.int64)
        remap[used] = np.arange(len(used))
        v, t = np.asarray(v)[used], remap[t]
    return TetMesh(v, t, name=mesh.name)


def _lattice(mesh: Mesh, spacing: float, src: str, refinements: int = LATTICE_REFINEMENTS):
    """The cut lattice at ``spacing``, or at half of it (up to ``refinements`` times) while it leaves fewer than
    :data:`LATTICE_MIN_VERTS` vertices or nothing inside: a coarse mesh of a thin shape (a SHREC'07 spring at two
    edge lengths kept 15 vertices)."""
    from .stuffing import lattice_tetrahedralize

    best = None
    for i in range(refinements + 1):
        try:
            best = lattice_tetrahedralize(mesh.verts, mesh.triangles, spacing, source=src)
        except SpecdescError as exc:
            if best is not None:  # the finer lattice is too large for memory: keep the coarser solid
                return best
            if "lies inside" not in exc.fault or i == refinements:
                raise
        else:
            if len(best[0]) >= LATTICE_MIN_VERTS:
                return best
        if i < refinements:
            log.info("%s: the lattice of spacing %.4g leaves %s; refined to %.4g", src, spacing,
                     "nothing inside" if best is None else f"{len(best[0])} vertices", spacing / 2)
            spacing /= 2
    return best


@contextlib.contextmanager
def _scratch_dir():
    """Run in a temporary working folder, removed afterwards (the process's folder is restored)."""
    here = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="specdesc-mesher-") as tmp:
        os.chdir(tmp)
        try:
            yield
        finally:
            os.chdir(here)


def _tetgen(V, F, L, src):
    """TetGen in a child process of its own: on some self-intersecting surfaces (one TOSCA shape in 76) it
    corrupts its heap and aborts, which must cost that shape, not the worker and the run."""
    try:
        import tetgen  # noqa: F401  (installed? say so here, not in the child)
    except ImportError:
        raise SpecdescError("mesher 'tetgen' needs it: pip install 'specdesc[volume]'", src) from None
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures.process import BrokenProcessPool

    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else None
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context(method)) as pool:
        try:
            return pool.submit(_tetgen_here, V, F, L, src).result()
        except BrokenProcessPool:
            raise SpecdescError("TetGen crashed on this surface (it does on some that intersect themselves); use "
                                "mesher='lattice' (the default) or 'ftetwild', which mesh such surfaces", src) from None


def _tetgen_here(V, F, L, src):
    import tetgen

    try:
        tg = tetgen.TetGen(V, F)
        out = tg.tetrahedralize(quality=True, minratio=TETGEN_MINRATIO, mindihedral=TETGEN_MINDIHEDRAL,
                                maxvolume=L**3 / (6.0 * np.sqrt(2.0)), fixedvolume=True, steinerleft=-1, quiet=True, nowarning=True)
    except RuntimeError as exc:
        text = str(exc)
        if "intersect" in text.lower():
            raise SpecdescError("TetGen found the surface intersecting itself; use mesher='lattice' (the default) "
                                "or 'ftetwild', which mesh such surfaces", src) from None
        raise SpecdescError(f"TetGen failed: {text}", src) from None
    v, t = out[0], out[1]
    if t is None or len(t) == 0:
        raise SpecdescError("TetGen made no tetrahedra (is the surface closed and oriented?)", src)
    return v, t


_FTW = []


def _ftetwild_module(src):
    """pytetwild's compiled extension, loaded by itself: the package's ``__init__`` imports pyvista
    (and VTK, 140 MB), which only its mesh-object interface needs."""
    if _FTW:
        return _FTW[0]
    spec = importlib.util.find_spec("pytetwild")
    if spec is None or not spec.submodule_search_locations:
        raise SpecdescError("mesher 'ftetwild' needs pytetwild: pip install 'specdesc[volume]'", src)
    folder = Path(list(spec.submodule_search_locations)[0])
    found = sorted(folder.glob("PyfTetWildWrapper*.so")) + sorted(folder.glob("PyfTetWildWrapper*.pyd"))
    if not found:
        raise SpecdescError(f"pytetwild is installed in {folder} without its compiled extension", src)
    loader = importlib.machinery.ExtensionFileLoader("PyfTetWildWrapper", str(found[0]))
    module = importlib.util.module_from_spec(importlib.util.spec_from_file_location("PyfTetWildWrapper", found[0],
                                                                                  loader=loader))
    loader.exec_module(module)
    _FTW.append(module)
    return module


def _ftetwild(V, F, L, src):
    ftw = _ftetwild_module(src)
    try:
        v, t = ftw.tetrahedralize_mesh(V, F.view(np.uint32), True, False, 0.0, float(L), FTETWILD_EPSILON, 10.0,
                                       False, 1, 80, 6, True, False, False, np.zeros((0, 3)),
                                       np.zeros((0, 4), dtype=np.int32), np.zeros(0))
    except Exception as exc:  # the extension raises RuntimeError or its own types
        raise SpecdescError(f"fTetWild failed: {type(exc).__name__}: {exc}", src) from None
    if len(t) == 0:
        raise SpecdescError("fTetWild made no tetrahedra", src)
    return v, t
