"""From a mesh to its Spectrum: clean, assemble the operator, solve once, cache.

:func:`compute_spectrum` is the public entry point (``specdesc.compute_spectrum``): a mesh or a
file, an operator and its parameters, how many eigenpairs.
"""

from __future__ import annotations

import logging
import os
from dataclasses import replace
from typing import Any

import numpy as np
from scipy.sparse.linalg import ArpackError

from ..errors import SpecdescError
from ..mesh.clean import clean_mesh
from ..mesh.core import Mesh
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


def as_mesh(mesh_or_path) -> Mesh:
    if isinstance(mesh_or_path, Mesh):
        return mesh_or_path
    if isinstance(mesh_or_path, (str, os.PathLike)):
        from ..mesh.io import read_mesh

        return read_mesh(mesh_or_path)
    raise SpecdescError(f"expected a Mesh or a file path, got {type(mesh_or_path).__name__}")


def compute_spectrum(
    mesh: Mesh | str | os.PathLike,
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
    """Spectrum of ``operator`` on ``mesh`` after cleaning.

    Give either ``k`` (eigenvalues in all, zero modes included) or ``n_nonzero`` (eigenvalues after
    the zero modes, one per connected component).

    Parameters
    ----------
    mesh : Mesh or path
        A mesh, or a mesh file (OFF, PLY, OBJ, STL).
    operator : str, default "cotangent"
        A registered operator: "cotangent", "graph", "robust".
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
        The operator's parameters (``mass=`` for cotangent, ``t=`` for graph, ``mollify_factor=``
        for robust); None takes the operator's default.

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
    mesh = as_mesh(mesh)
    op = get_operator(operator)
    params = op.resolve(operator_params)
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


def _solve(mesh, op, params, k, n_nonzero, vectors, check, solver) -> Spectrum:
    cleaned, report = clean_mesh(mesh, drop_zero_area=op.drop_zero_area)
    c = report.n_components
    total, n_vec = wanted(c, k, n_nonzero, vectors)
    if total > cleaned.n_verts:
        asked = f"{total} eigenvalues" if k is not None else f"{n_nonzero} nonzero eigenvalues (+{c} zero modes)"
        raise SpecdescError(
            f"asked for {asked}, but the mesh has only {cleaned.n_verts} vertices after cleaning", mesh.name
        )
    A, B = op(cleaned, **params)
    solver = dict(solver)
    info = solver.pop("info", None) or SolveInfo()
    try:
        evals, evecs = eigensolve(A, B, total, vectors=n_vec, n_zero=c, check=check, info=info, **solver)
    except (np.linalg.LinAlgError, ArpackError) as exc:  # the package's error, naming the mesh
        raise SpecdescError(f"the eigensolver failed on the {op.name} operator ({type(exc).__name__}: {exc}) "
                            f"with {cleaned.n_verts} vertices in {c} components", mesh.name) from exc
    if info.fallback:
        log.warning("%s: the block Lanczos did not converge on the %s operator (%d eigenvalues); ARPACK finished "
                    "the solve (%d solves in all)", mesh.name, op.name, total, info.n_solves)
    if evecs is not None and evecs.shape[1] > n_vec:
        evecs = np.ascontiguousarray(evecs[:, :n_vec])
    return Spectrum(
        evals=evals,
        evecs=evecs,
        mass=np.asarray(B.sum(axis=1)).ravel(),
        n_components=c,
        area=cleaned.area,
        volume=cleaned.volume(),
        n_verts=cleaned.n_verts,
        operator=op.name,
        params=params,
        source=mesh.name,
        cleaning=report.as_dict(),
    )
