"""From a shape to its Spectrum: clean, assemble the operator, solve once, cache.

:func:`compute_spectrum` is the public entry point (``specdesc.compute_spectrum``): a mesh, a point
cloud or a file, an operator and its parameters, how many eigenpairs.
"""

from __future__ import annotations

import logging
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
from ..operators import get_operator
from .backend import SolveInfo, eigensolve
from .cache import SpectrumCache, spectrum_key
from .record import Spectrum, wanted

log = logging.getLogger(__name__)

CacheArg = bool | str | os.PathLike | SpectrumCache | None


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
    if isinstance(shape_or_path, (Mesh, PointCloud)):
        return shape_or_path
    if isinstance(shape_or_path, (str, os.PathLike)):
        from ..mesh.io import read_shape

        return read_shape(shape_or_path)
    raise SpecdescError(f"expected a Mesh, a PointCloud or a file path, got {type(shape_or_path).__name__}")


def compute_spectrum(
    mesh: Mesh | PointCloud | str | os.PathLike,
    operator: str = "cotangent",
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
    operator : str, default "cotangent"
        A registered operator: "cotangent" (meshes), "graph", "lle", "robust".
    k, n_nonzero : int
    vectors : bool or int, default False
        Also compute B-orthonormal eigenvectors: True for every eigenvalue, or an int for that
        many after the zero modes (the zero modes' vectors come along).
    cache : bool, path or SpectrumCache, default True
        Where cached spectra live (True: ``$SPECDESC_CACHE`` or ``~/.cache/specdesc``).
    check : bool, default False
        Verify the eigenvalue count by Sylvester's law of inertia (see the backend).
    solver : dict, optional
        Extra keyword arguments for :func:`specdesc.spectrum.backend.eigensolve`.
    **operator_params
        The operator's parameters (``mass=`` for cotangent, ``t=``, ``t_rule=`` and on point clouds
        ``n_neighbors=`` for graph, ``mollify_factor=`` and on point clouds ``n_neighbors=`` for robust,
        ``reg=`` for lle);
        None takes the operator's default; a parameter of the other kind of shape is ignored.

    Examples
    --------
    >>> s = specdesc.compute_spectrum("cat0.off", "cotangent", k=10, vectors=True)   # doctest: +SKIP
    >>> s.evals, s.evecs, s.mass, s.n_components, s.area                              # doctest: +SKIP
    """
    if (k is None) == (n_nonzero is None):
        raise SpecdescError("give exactly one of k (all eigenvalues) or n_nonzero (after the zero modes)")
    want = k if k is not None else n_nonzero
    if not isinstance(want, (int, np.integer)) or want < 1:
        raise SpecdescError(f"the number of eigenvalues must be a positive integer, got {want!r}")
    mesh = as_shape(mesh)
    op = get_operator(operator)
    op.check_kind(mesh.kind, mesh.name)
    params = op.resolve(operator_params, mesh.kind)
    store = resolve_cache(cache)
    key = None
    if store is not None:
        key = spectrum_key(mesh.fingerprint(), op.name, params, {"drop_zero_area": op.drop_zero_area})
        hit = store.load(key, n_nonzero=n_nonzero, k=k, vectors=vectors)
        if hit is not None:
            return replace(hit, source=mesh.name)
    try:
        spec = _solve(mesh, op, params, k, n_nonzero, vectors, check, solver or {})
    except SpecdescError as exc:
        if exc.source is None and mesh.name:
            raise SpecdescError(exc.fault, mesh.name) from exc
        raise
    if store is not None:
        store.store(key, spec)
    return spec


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
        A, B = op(cleaned, **params)
        report = replace(report, n_components=graph_components(A))
        if report.n_components > 1:
            log.warning("%s: the %s operator's neighbourhood graph has %d connected components (%s): one zero "
                        "eigenvalue each is dropped; if the cloud is one surface, raise n_neighbors", mesh.name,
                        op.name, report.n_components, ", ".join(f"{k}={v}" for k, v in params.items()))
    c = report.n_components
    total, n_vec = wanted(c, k, n_nonzero, vectors)
    _check_size(total, k, n_nonzero, c, cleaned, mesh.name)
    if not cloud:
        A, B = op(cleaned, **params)
    solver = dict(solver)
    info = solver.pop("info", None) or SolveInfo()
    try:
        evals, evecs = eigensolve(A, B, total, vectors=n_vec, n_zero=c, check=check, info=info, **solver)
    except (np.linalg.LinAlgError, ArpackError) as exc:  # the package's error, naming the mesh
        raise SpecdescError(f"the eigensolver failed on the {op.name} operator ({type(exc).__name__}: {exc}) "
                            f"with {cleaned.n_verts} {'points' if cloud else 'vertices'} in {c} components",
                            mesh.name) from exc
    if info.fallback:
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
        area=(float(mass.sum()) if op.area_mass else float("nan")) if cloud else cleaned.area,
        volume=float("nan") if cloud else cleaned.volume(),
        n_verts=cleaned.n_verts,
        operator=op.name,
        params=params,
        source=mesh.name,
        cleaning=report.as_dict(),
    )
