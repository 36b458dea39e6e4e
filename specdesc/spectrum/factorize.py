"""Sparse Cholesky factorizations of the shifted operator ``A - sigma B``, behind one function.

:func:`factorize` returns a solver ``x = M^{-1} b`` and the name of the factorization that made it:
scikit-sparse's CHOLMOD where it is installed, else cholespy's (the wheel LaPy uses), else SuperLU;
sksparse_minimal's CHOLMOD only when asked for, since it and cholespy cannot share a process.
"""

from __future__ import annotations

import logging
import sys

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from .._optional import available
from ..errors import SpecdescError

log = logging.getLogger(__name__)

#: the factorizations :func:`factorize` knows; ``auto`` picks the first of :data:`AUTO` that works
FACTORIZATIONS = ("auto", "simplicial", "supernodal", "cholmod", "cholespy", "sksparse_minimal", "superlu")
#: what ``auto`` tries, in order (``chosen``: simplicial or supernodal by the analysis's flop count)
AUTO = ("chosen", "cholmod", "cholespy", "superlu")
#: reasons already logged (once per process)
_WARNED: set[str] = set()


def factorize(M: sp.csc_matrix, method: str = "auto", *, coords=None, info=None):
    """A solver ``x = M^{-1} b`` (1-D or 2-D ``b``) for symmetric positive definite ``M``.

    ``auto`` tries, in order: CHOLMOD through its C interface (:mod:`specdesc.spectrum.cholmod`):
    ``simplicial`` (cholespy's library) where the analysis counts at most
    :data:`~specdesc.spectrum.cholmod.SIMPLICIAL_MAX_FLOPS`, else ``supernodal`` (cvxopt's library, on
    OpenBLAS), each with block solves; ``cholmod``, scikit-sparse's CHOLMOD where it imports (``pip
    install scikit-sparse``, built against the system's SuiteSparse); ``cholespy`` through its own
    interface (what LaPy uses); SuperLU. A Cholesky factor is accepted only when a test solve has a small
    residual. Returns ``(solve, name)``, the name of the factorization made.

    ``coords`` (a position per unknown, optional) lets the CHOLMOD factorizations try a nested
    dissection beside AMD on a large problem (:mod:`specdesc.spectrum.ordering`); ``info`` (a
    :class:`~specdesc.spectrum.backend.SolveInfo`), when given, gets the ordering used.

    ``sksparse_minimal`` (``pip install 'specdesc[sksparse_minimal]'``) only when asked for:
    sksparse_minimal and cholespy register a compiled type of one name, so whichever is imported
    second fails, and specdesc must not break cholespy for another library in the same process
    (LaPy's ``use_cholmod=True``). The CHOLMOD factorizations register nothing and coexist with both.

    Measured (benchmarks/README.md, one thread): on TOSCA's michael0 the simplicial path factors in 0.10 s
    and solves a block of 8 in 13 ms, against cholespy's own 0.51 s and 20 ms and the supernodal path's
    0.17 s and 31 ms; on the 164k sphere the supernodal path factors in 0.55 s against the simplicial
    1.9 s (its block solves 106 against 80 ms).
    """
    order = list(AUTO) if method == "auto" else [method]
    errors = []
    for name in order:
        if name == "cholmod" and not available("sksparse.cholmod"):
            if method == "cholmod":
                raise SpecdescError("factorization 'cholmod' needs scikit-sparse (built against SuiteSparse: "
                                    "apt-get install libsuitesparse-dev; pip install 'scikit-sparse<0.5')")
            continue
        if name == "cholespy" and method == "auto" and "sksparse_minimal" in sys.modules:
            continue  # sksparse_minimal was asked for earlier: cholespy can no longer load here
        try:
            if name in ("chosen", "simplicial", "supernodal"):
                solve, name = _ctypes_cholmod(M, "auto" if name == "chosen" else name, coords, info)
            else:
                solve = _FACTORIZERS[name](M)
        except SpecdescError as exc:
            if method != "auto":
                raise
            errors.append(f"{name}: {exc}")
            if name == "chosen" and str(exc) not in _WARNED:
                _WARNED.add(str(exc))
                log.warning("CHOLMOD through its C interface unavailable, trying the next factorization: %s", exc)
            continue
        except Exception as exc:
            errors.append(f"{name}: {type(exc).__name__}: {exc}")
            continue
        if name != "superlu" and not _residual_ok(M, solve):
            errors.append(f"{name}: inaccurate factor (matrix not positive definite?)")
            continue
        return solve, name
    raise SpecdescError("could not factorize the shifted operator: " + "; ".join(errors))


#: why cholespy and sksparse_minimal exclude each other (see :func:`factorize`)
_CONFLICT = ("cholespy and sksparse_minimal cannot both be loaded in one process (both register a compiled type "
             "named CholeskySolver); {other} is loaded already: use factorization='{used}' (or 'supernodal', "
             "which coexists with both), or a fresh process")


def _cholespy(M):
    """cholespy's CHOLMOD (simplicial), given the matrix as CSR arrays of its own (as LaPy does: cholespy
    copies CSR input, while it may reallocate CSC input it was handed)."""
    try:
        from cholespy import CholeskySolverD, MatrixType
    except ImportError as exc:
        if "sksparse_minimal" in sys.modules:
            raise SpecdescError(_CONFLICT.format(other="sksparse_minimal", used="sksparse_minimal")) from exc
        raise

    n = M.shape[0]
    M = sp.csr_matrix(M)
    M.sort_indices()
    fac = CholeskySolverD(n, M.indptr.astype(np.int32), M.indices.astype(np.int32),
                          np.array(M.data, dtype=np.float64), MatrixType.CSR)

    def solve(b):
        b = np.ascontiguousarray(b, dtype=np.float64)
        x = np.empty_like(b)
        fac.solve(b, x)
        return x

    return solve


def _ctypes_cholmod(M, kind: str, coords=None, info=None):
    """CHOLMOD's simplicial or supernodal factorization and its block solves
    (:mod:`specdesc.spectrum.cholmod`): ``(solve, the factorization made)``."""
    from .cholmod import Cholesky

    fac = Cholesky(M, kind, coords=coords)
    if info is not None:
        info.ordering = fac.ordering
    return fac.solve, fac.method


_WARNED_SKSPARSE_MINIMAL = []


def _sksparse_minimal(M):
    """CHOLMOD's supernodal factorization (sksparse_minimal's bundled CHOLMOD with its default
    orderings, AMD or METIS), turned into a simplicial LL' factor for the solves. Only on request:
    loading it breaks cholespy in this process (see :func:`factorize`).

    Against cholespy's simplicial factorization (nested dissection), on the shifted cotangent problem of
    the 41k / 164k spheres: factor 0.32 / 2.2 s against 0.69 / 5.4 s; a block of 8 solved in 25 / 76-89 ms
    against 13 / 65 ms, 56 / 190 ms with the supernodal factor itself. Whole solves (the same columns):
    0.70-0.90 of cholespy's time on TOSCA meshes and spheres (michael0's graph problem 0.80, its cotangent
    one 0.90; the 164k sphere 0.70).
    """
    if "cholespy" in sys.modules:
        raise SpecdescError(_CONFLICT.format(other="cholespy", used="cholespy"))
    try:
        from sksparse_minimal._cholespy_core import CholeskySolver
    except ImportError:
        raise SpecdescError("factorization 'sksparse_minimal' needs it: pip install 'specdesc[sksparse_minimal]' "
                            "(it cannot share a process with cholespy, which LaPy uses)") from None
    if not _WARNED_SKSPARSE_MINIMAL:
        _WARNED_SKSPARSE_MINIMAL.append(True)
        log.warning("factorization 'sksparse_minimal' loaded it: cholespy, and LaPy's use_cholmod=True, "
                    "cannot be imported in this process any more")

    M = M.tocsc()
    M.sort_indices()
    fac = CholeskySolver(M.shape[0], M.indptr.astype(np.int32), M.indices.astype(np.int32),
                         np.ascontiguousarray(M.data, dtype=np.float64))
    fac.change_factor(1, 0)

    def solve(b):
        b = np.ascontiguousarray(b, dtype=np.float64)
        x = np.empty_like(b)
        fac.solve(b, x, 0)
        return x

    return solve


def _cholmod(M):
    from sksparse.cholmod import cholesky

    fac = cholesky(M.tocsc())
    return lambda b: fac(np.asarray(b, dtype=np.float64))


def _superlu(M):
    lu = splu(M.tocsc())
    return lambda b: lu.solve(np.asarray(b, dtype=np.float64))


_FACTORIZERS = {"cholespy": _cholespy, "sksparse_minimal": _sksparse_minimal, "cholmod": _cholmod,
                "superlu": _superlu}


def _residual_ok(M, solve) -> bool:
    b = np.random.default_rng(0).standard_normal(M.shape[0])
    x = solve(b)
    if not np.isfinite(x).all():
        return False
    r = np.linalg.norm(M @ x - b) / np.linalg.norm(b)
    return bool(r < 1e-6)
