"""From a shape to its Spectrum: clean, assemble the operator, solve once, cache.

:func:`compute_spectrum` is the public entry point (``specdesc.compute_spectrum``): a mesh, a point
cloud or a file, an operator and its parameters, how many eigenpairs.

A shape whose largest extent lies outside ``[2**-SAFE_EXPONENT, 2**SAFE_EXPONENT]`` (about 1e-30 to
1e30) is cleaned and solved as a copy scaled by a power of two to an extent in ``[0.5, 1)``: such a
scaling is exact in floating point, and it keeps areas (length squared) and cross products (length
to the fourth) clear of underflow and overflow, so that a valid mesh at 1e-160 or 1e200 is not
taken for a degenerate one. The spectrum is scaled back (eigenvalues of an area mass by the square
of the factor, mass and area by its inverse, eigenvectors to stay B-orthonormal); a value that
cannot be represented in double precision then is an error that names the scale.
"""

from __future__ import annotations

import logging
import math
import os
from dataclasses import replace
from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import ArpackError

from ..errors import SpecdescError
from ..mesh.clean import clean_shape
from ..mesh.core import Mesh
from ..mesh.pointcloud import PointCloud
from ..operators import OperatorSpec, get_operator
from .backend import SolveInfo, eigensolve
from .cache import SpectrumCache, spectrum_key
from .record import Spectrum, wanted

log = logging.getLogger(__name__)

CacheArg = bool | str | os.PathLike | SpectrumCache | None

#: how the solves of this process went, by kind (see :func:`solve_counts`)
_COUNTS: dict[str, int] = {}


def solve_counts() -> dict[str, int]:
    """How this process's spectra were made so far: ``cache`` (read from the cache), ``dense``,
    ``block`` (block Lanczos), ``arpack``, ``fallback`` (block Lanczos gave up, ARPACK finished),
    ``factorization:<name>`` and ``ordering:<name>`` (the supernodal factorization's: ``amd`` or
    ``nested-dissection``) counts. The batch pipeline adds its workers' counts to its own process's,
    and ``features``: descriptor outputs it read from the feature cache instead."""
    return dict(_COUNTS)


def add_solve_counts(counts: dict[str, int]) -> None:
    """Add ``counts`` (another process's :func:`solve_counts` delta) to this process's."""
    for k, v in counts.items():
        _COUNTS[k] = _COUNTS.get(k, 0) + int(v)


def _count(key: str) -> None:
    _COUNTS[key] = _COUNTS.get(key, 0) + 1


#: shapes whose largest extent is outside [2^-SAFE_EXPONENT, 2^SAFE_EXPONENT] are solved rescaled
SAFE_EXPONENT = 100
#: at most this many connected components (zero modes) are solved for; more is refused up front
MAX_COMPONENTS = 64


def resolve_cache(cache: CacheArg) -> SpectrumCache | None:
    """``True``: the default cache directory; ``False``/``None``: no cache; a path or a SpectrumCache."""
    if cache is True:
        return SpectrumCache()
    if cache is False or cache is None:
        return None
    if isinstance(cache, SpectrumCache):
        return cache
    return SpectrumCache(cache)


def as_shape(shape_or_path) -> Mesh | PointCloud:
    """A Mesh or PointCloud as given, or read from a file (:func:`specdesc.read_shape`)."""
    if isinstance(shape_or_path, (Mesh, PointCloud)) or getattr(shape_or_path, "kind", None) == "tetmesh":
        return shape_or_path
    if isinstance(shape_or_path, (str, os.PathLike)):
        from ..mesh.io import read_shape

        return read_shape(shape_or_path)
    raise SpecdescError(f"expected a Mesh, a PointCloud or a file path, got {type(shape_or_path).__name__}")


def compute_spectrum(
    mesh: Mesh | PointCloud | str | os.PathLike,
    operator: "str | OperatorSpec" = "cotangent",
    *,
    k: int | None = None,
    n_nonzero: int | None = None,
    vectors: bool | int = False,
    cache: CacheArg = True,
    check: bool = False,
    solver: dict[str, Any] | None = None,
    **operator_params: Any,
) -> Spectrum:
    """Spectrum of ``operator`` on ``mesh`` (a mesh or a point cloud) after cleaning.

    Give either ``k`` (eigenvalues in all, zero modes included) or ``n_nonzero`` (eigenvalues after
    the zero modes, one per connected component: of a mesh's edge graph, of the operator's
    neighbourhood graph on a point cloud).

    Parameters
    ----------
    mesh : Mesh, PointCloud or path
        A shape, or a file (OFF, PLY, OBJ, STL; point clouds also XYZ, PTS, TXT).
    operator : str or OperatorSpec, default "cotangent"
        A registered operator: "cotangent" (meshes), "graph", "lle", "robust"; or an
        :class:`~specdesc.operators.OperatorSpec` (its parameters resolved already).
    k, n_nonzero : int, optional
        Eigenvalues wanted: ``k`` in all, or ``n_nonzero`` after the zero modes; exactly one, a
        positive integer.
    vectors : bool or int, default False
        Also compute B-orthonormal eigenvectors: True for every eigenvalue, or an int for that
        many after the zero modes (the zero modes' vectors come along).
    cache : bool, path, SpectrumCache or None, default True
        Where cached spectra live (True: :func:`~specdesc.spectrum.default_cache_dir`, that is
        ``$SPECDESC_CACHE/spectra`` or ``~/.cache/specdesc/spectra``; False or None: no cache).
    check : bool, default False
        Verify the eigenvalue count by Sylvester's law of inertia (see the backend).
    solver : dict, optional
        Extra keyword arguments for :func:`specdesc.spectrum.backend.eigensolve`.
    **operator_params
        The operator's parameters (``mass=`` for cotangent, ``t=``, ``t_rule=`` and on point clouds
        ``n_neighbors=`` for graph, ``mollify_factor=`` and on point clouds ``n_neighbors=`` for robust,
        ``reg=`` for lle);
        None takes the operator's default; a parameter of the other kind of shape is ignored.

    Returns
    -------
    Spectrum
        The eigenvalues (``k`` of them, or ``n_components + n_nonzero``), the eigenvectors asked for,
        the mass, and what the solve was of (operator, parameters of the shape's kind, cleaning report).

    Raises
    ------
    SpecdescError
        Not exactly one of ``k`` and ``n_nonzero``, or not a positive integer; a shape that cannot be
        read; an unknown operator or parameter; an operator that does not take the shape's kind; more
        eigenvalues than the cleaned shape has vertices or points; more than :data:`MAX_COMPONENTS`
        connected components; an eigensolver failure. The message names the shape.

    Examples
    --------
    >>> import specdesc
    >>> from specdesc.mesh.shapes import icosphere
    >>> s = specdesc.compute_spectrum(icosphere(1), "cotangent", k=5, vectors=True, cache=False)
    >>> [round(float(x), 4) for x in s.evals], s.evecs.shape, s.mass.shape, s.n_components
    ([0.0, 2.0, 2.0, 2.0, 5.488], (42, 5), (42,), 1)
    >>> g = specdesc.compute_spectrum(icosphere(1), "graph", n_nonzero=3, t_rule="median", cache=False)
    >>> g.k, g.params
    (4, {'alpha': 0.0, 't': None, 't_rule': 'median'})
    >>> try:
    ...     specdesc.compute_spectrum(icosphere(1), k=50, cache=False)
    ... except specdesc.SpecdescError as e:
    ...     print(e)
    icosphere1: asked for 50 eigenvalues, but the mesh has only 42 vertices after cleaning
    """
    if (k is None) == (n_nonzero is None):
        raise SpecdescError("give exactly one of k (all eigenvalues) or n_nonzero (after the zero modes)")
    want = k if k is not None else n_nonzero
    if not isinstance(want, (int, np.integer)) or want < 1:
        raise SpecdescError(f"the number of eigenvalues must be a positive integer, got {want!r}")
    mesh = as_shape(mesh)
    spec = OperatorSpec.make(operator, operator_params)  # the parameters checked once, here or by the caller
    op = get_operator(spec.name)
    op.check_kind(mesh.kind, mesh.name)
    params = spec.for_kind(mesh.kind)
    store = resolve_cache(cache)
    key = None
    if store is not None:
        extra = {"drop_zero_area": op.drop_zero_area}
        if op.dim == 3 and mesh.kind == "mesh":  # solved on its solid: a new mesher's solid is a new spectrum
            from ..mesh.tetrahedralize import TET_CACHE_VERSION

            extra["solid"] = TET_CACHE_VERSION
        key = spectrum_key(mesh.fingerprint(), op.name, params, extra)
        hit = store.load(key, n_nonzero=n_nonzero, k=k, vectors=vectors)
        if hit is not None:
            _count("cache")
            return replace(hit, source=mesh.name, area_mass=spec.area_mass)
    try:
        e = scale_exponent(mesh)
        if e:
            spec = _solve_rescaled(mesh, op, params, e, k, n_nonzero, vectors, check, solver or {})
        else:
            spec = _solve(mesh, op, params, k, n_nonzero, vectors, check, solver or {})
    except SpecdescError as exc:
        if exc.source is None and mesh.name:
            raise SpecdescError(exc.fault, mesh.name) from exc
        raise
    if store is not None:
        store.store(key, spec)
    return spec


def scale_exponent(shape) -> int:
    """0 when the shape's largest extent is within ``[2**-SAFE_EXPONENT, 2**SAFE_EXPONENT]``, else the
    power of two ``e`` that brings it into ``[0.5, 1)`` (the shape is solved as ``verts * 2**e``)."""
    v = shape.verts
    if not len(v):
        return 0
    ext = float(np.max(v.max(axis=0) - v.min(axis=0)))
    if not (np.isfinite(ext) and ext > 0):
        return 0
    e = math.frexp(ext)[1]
    return -e if abs(e) > SAFE_EXPONENT else 0


def _scaled(shape, e: int):
    """``shape`` with its coordinates times ``2**e`` (exact), same name."""
    if isinstance(shape, PointCloud):
        return PointCloud._from_arrays(np.ldexp(shape.points, e), shape.normals, shape.name)
    return shape.with_verts(np.ldexp(shape.verts, e))


def _solve_rescaled(mesh, op, params, e, k, n_nonzero, vectors, check, solver) -> Spectrum:
    """:func:`_solve` on ``mesh * 2**e``, its spectrum scaled back to ``mesh``'s units."""
    scaled_params = {p: (np.ldexp(float(v), power * e) if p in op.length_params and v is not None else v)
                     for p, v in params.items() for power in [op.length_params.get(p, 0)]}
    spec = _solve(_scaled(mesh, e), op, scaled_params, k, n_nonzero, vectors, check, solver)
    ext = float(np.max(mesh.verts.max(axis=0) - mesh.verts.min(axis=0)))
    if op.area_mass:  # lengths times 2^e: eigenvalues times 2^-2e, mass (area or volume) times 2^(dim e)
        with np.errstate(over="ignore", under="ignore"):
            evals, mass = np.ldexp(spec.evals, 2 * e), np.ldexp(spec.mass, -op.dim * e)
            # B-orthonormal eigenvectors scale as mass^-1/2
            evecs = None if spec.evecs is None else (np.ldexp(spec.evecs, e) if op.dim == 2 else
                                                     spec.evecs * 2.0 ** (op.dim * e / 2))
    else:  # a graph's weights and degrees do not change with the scale
        evals, mass, evecs = spec.evals, spec.mass, spec.evecs
    tiny = np.finfo(np.float64).tiny
    for what, x in (("eigenvalues", evals), ("mass entries", mass), ("eigenvectors", evecs)):
        if x is None:
            continue
        if not np.isfinite(x).all() or ((x != 0) & (np.abs(x) < tiny)).any() or (what == "mass entries" and not (x > 0).all()):
            raise SpecdescError(
                f"the shape's extent is {ext:.3g}: at that scale its {op.name} {what} (computed at extent 1 and "
                f"scaled back) are beyond double precision; scale the shape to an extent between 1e-30 "
                f"and 1e30 (operators whose spectrum does not depend on the scale, such as graph and lle, are not "
                f"affected)", mesh.name)

    def back(x: float, power: int) -> float:
        with np.errstate(over="ignore", under="ignore"):
            y = float(np.ldexp(x, power)) if np.isfinite(x) else x
        if np.isfinite(x) and x != 0 and (not np.isfinite(y) or abs(y) < tiny):
            log.info("%s: at extent %.3g the shape's %s is beyond double precision (NaN)", mesh.name, ext,
                        "area" if power == -2 * e else "volume")
            return float("nan")
        return y

    log.info("%s: extent %.3g, solved as a copy scaled by 2^%d", mesh.name, ext, e)
    return replace(spec, evals=evals, evecs=evecs, mass=mass, area=back(spec.area, -2 * e),
                   volume=back(spec.volume, -3 * e), params=params)


def _solid_of(surface, op, params):
    """The tetrahedral mesh of the solid a cleaned closed surface bounds, for a 3-D operator: the operator's
    ``edge_length`` and ``mesher`` parameters, cached as a kept mesh is
    (:func:`~specdesc.mesh.tetrahedralize.tetrahedralize`)."""
    from ..mesh.tetrahedralize import tetrahedralize

    kw = {p: params[p] for p in ("edge_length", "mesher") if p in params}
    return tetrahedralize(surface, **kw)


def _check_size(total, k, n_nonzero, c, cleaned, source) -> None:
    if total > cleaned.n_verts:
        asked = f"{total} eigenvalues" if k is not None else f"{n_nonzero} nonzero eigenvalues (+{c} zero modes)"
        what = "the point cloud has only {} points" if cleaned.kind == "pointcloud" else \
            "the mesh has only {} vertices"
        raise SpecdescError(f"asked for {asked}, but {what.format(cleaned.n_verts)} after cleaning", source)


def graph_components(A: sp.spmatrix) -> int:
    """Connected components of the graph of ``A``'s nonzero off-diagonal entries."""
    G = sp.csr_matrix(A, copy=True)
    G.eliminate_zeros()
    return int(connected_components(G, directed=False)[0])


def _solve(mesh, op, params, k, n_nonzero, vectors, check, solver) -> Spectrum:
    cleaned, report = clean_shape(mesh, drop_zero_area=op.drop_zero_area)
    cloud = cleaned.kind == "pointcloud"
    if cloud:  # the pieces are those of the operator's own neighbourhood graph
        A, B = op.assemble(cleaned, params)
        report = replace(report, n_components=graph_components(A))
        if report.n_components > 1:
            log.warning("%s: the %s operator's neighbourhood graph has %d connected components (%s): one zero "
                        "eigenvalue each is dropped; if the cloud is one surface, raise n_neighbors", mesh.name,
                        op.name, report.n_components, ", ".join(f"{k}={v}" for k, v in params.items()))
    c = report.n_components
    if c > MAX_COMPONENTS:
        what = "the point cloud's neighbourhood graph" if cloud else "the mesh"
        fix = ("raise n_neighbors, or remove outlying points" if cloud else
               "weld it (specdesc.clean_mesh(mesh, weld_tolerance=...)) if it is a soup of unwelded faces, or keep "
               "its largest component (specdesc.largest_component(mesh))")
        asked = f"{k} eigenvalues" if k is not None else f"{n_nonzero} nonzero eigenvalues"
        raise SpecdescError(f"{what} has {c} connected components: one zero eigenvalue each would be solved for "
                            f"before the {asked} asked, and at most {MAX_COMPONENTS} are; {fix}", mesh.name)
    solid = None
    if op.dim == 3:  # the solid: tetrahedralized from a closed surface (a step of its own, cached), or given
        solid = cleaned if cleaned.kind == "tetmesh" else _solid_of(cleaned, op, params)
        A, B = op.assemble(solid, {p: v for p, v in params.items() if p in op.parameters("tetmesh")})
        # Neumann: one zero eigenvalue per piece of the solid; Dirichlet: none
        c = 0 if params.get("boundary") == "dirichlet" else graph_components(A)
        cleaned = solid
    total, n_vec = wanted(c, k, n_nonzero, vectors)
    _check_size(total, k, n_nonzero, c, cleaned, mesh.name)
    if not cloud and solid is None:
        A, B = op.assemble(cleaned, params)
    solver = dict(solver)
    info = solver.pop("info", None) or SolveInfo()
    try:
        coords = cleaned.points if cloud else cleaned.verts
        if solid is not None and params.get("boundary") == "dirichlet":
            coords = coords[np.setdiff1d(np.arange(solid.n_verts), solid.boundary_vertices)]  # interior unknowns
        coords = coords if len(coords) == A.shape[0] else None  # the unknowns are the shape's points
        evals, evecs = eigensolve(A, B, total, vectors=n_vec, n_zero=c, coords=coords, check=check, info=info,
                                  **solver)
    except (np.linalg.LinAlgError, ArpackError) as exc:  # the package's error, naming the mesh
        raise SpecdescError(f"the eigensolver failed on the {op.name} operator ({type(exc).__name__}: {exc}) "
                            f"with {cleaned.n_verts} {'points' if cloud else 'vertices'} in {c} components",
                            mesh.name) from exc
    _count(info.method or "unknown")
    if info.factorization:
        _count(f"factorization:{info.factorization}")
    if info.ordering:
        _count(f"ordering:{info.ordering}")
    if info.fallback:
        _count("fallback")
        log.warning("%s: the block Lanczos did not converge on the %s operator (%d eigenvalues); ARPACK finished "
                    "the solve (%d solves in all)", mesh.name, op.name, total, info.n_solves)
    if evecs is not None and evecs.shape[1] > n_vec:
        evecs = np.ascontiguousarray(evecs[:, :n_vec])
    mass = np.asarray(B.sum(axis=1)).ravel()
    return Spectrum(
        evals=evals,
        evecs=evecs,
        mass=mass,
        n_components=c,
        area=(float(mass.sum()) if op.area_mass else float("nan")) if cloud else
        (float(solid.boundary().area) if solid is not None else cleaned.area),
        volume=float("nan") if cloud else (solid.volume if solid is not None else cleaned.volume()),
        n_verts=A.shape[0] if solid is not None else cleaned.n_verts,
        operator=op.name,
        params=params,
        area_mass=op.area_mass,
        dim=op.dim,
        source=mesh.name,
        cleaning=report.as_dict(),
    )
