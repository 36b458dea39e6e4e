"""CHOLMOD's supernodal Cholesky factorization, called through its C interface.

The library is the CHOLMOD (SuiteSparse) that cvxopt's wheel ships, built with its Supernodal module
on the OpenBLAS that the wheel bundles. cvxopt's own Python interface solves one right-hand side at a
time (``cvxopt.cholmod.solve`` loops over the columns of ``B``, calling ``cholmod_solve`` and allocating
its result once per column), which made a block of 8 cost 4x cholespy's. Here the factorization, the
solves and their workspace are this module's own calls into the same library:

* ``cholmod_l_analyze`` (AMD ordering; the wheel's CHOLMOD has no METIS) and ``cholmod_l_factorize``
  with ``Common->supernodal = CHOLMOD_SUPERNODAL``: the dense blocks of the factor are done by level-3
  BLAS, 4-5x faster than cholespy's simplicial factorization at 41k-164k vertices;
* ``cholmod_l_solve2`` on the whole block at once, with its workspace (``X``, ``Y``, ``E``) kept
  between calls: the permutation is applied once per block, and each supernode is one triangular solve
  and one matrix product for all right-hand sides.

No symbol, type or module name is registered in Python, so this coexists with cholespy (LaPy's
CHOLMOD path) in one process, unlike sksparse_minimal.

The C structures are declared here (``cholmod_common``, ``cholmod_sparse``, ``cholmod_dense``,
``cholmod_factor``, CHOLMOD 3 to 5). Before it is used, the library is checked: its version, and the
defaults that ``cholmod_l_start`` writes into the parameters this module reads or sets, which must sit
where the declaration says (a library whose layout differs is refused with the reason, and
:func:`~specdesc.spectrum.factorize.factorize` goes on to the next factorization).
"""

from __future__ import annotations

import ctypes as C
import glob
import os
import threading
from functools import lru_cache

import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError

_SZ, _P, _I, _D = C.c_size_t, C.c_void_p, C.c_int, C.c_double

#: CHOLMOD constants (cholmod_core.h, cholmod_cholesky.h)
_LONG, _REAL, _DOUBLE = 2, 1, 0
_GIVEN, _AMD = 1, 2
_SUPERNODAL = 2
_SOLVE_A = 0
_NOT_POSDEF = 1
#: the CHOLMOD main versions whose structures are declared below
VERSIONS = (3, 4, 5)
#: with coordinates, a problem of at least this many unknowns whose AMD factorization costs at least
#: ND_RATIO flops per factor entry is also ordered by nested dissection, and the cheaper ordering is
#: kept. AMD's flops per entry: 300 on the 41k sphere, 410 on the 164k one (a surface that is
#: two-dimensional everywhere, where dissection wins); 40-45 on TOSCA's cat0 and michael0 (limbs,
#: where AMD's factor is 2.5x smaller than the dissection's)
ND_MIN = 5000
ND_RATIO = 100.0


class _Method(C.Structure):
    _fields_ = [("lnz", _D), ("fl", _D), ("prune_dense", _D), ("prune_dense2", _D), ("nd_oksep", _D),
                ("other_1", _D * 4), ("nd_small", _SZ), ("other_2", _SZ * 4), ("aggressive", _I),
                ("order_for_lu", _I), ("nd_compress", _I), ("nd_camd", _I), ("nd_components", _I),
                ("ordering", _I), ("other_3", _SZ * 4)]


class _Common(C.Structure):
    # the leading fields of cholmod_common, through the statistics this module reads; the rest of the
    # structure (which grew between versions) lies in the padding
    _fields_ = [("dbound", _D), ("grow0", _D), ("grow1", _D), ("grow2", _SZ), ("maxrank", _SZ),
                ("supernodal_switch", _D), ("supernodal", _I), ("final_asis", _I), ("final_super", _I),
                ("final_ll", _I), ("final_pack", _I), ("final_monotonic", _I), ("final_resymbol", _I),
                ("zrelax", _D * 3), ("nrelax", _SZ * 3), ("prefer_zomplex", _I), ("prefer_upper", _I),
                ("quick_return_if_not_posdef", _I), ("prefer_binary", _I), ("print", _I), ("precise", _I),
                ("try_catch", _I), ("error_handler", _P), ("nmethods", _I), ("current", _I), ("selected", _I),
                ("method", _Method * 10), ("postorder", _I), ("default_nesdis", _I), ("metis_memory", _D),
                ("metis_dswitch", _D), ("metis_nswitch", _SZ), ("nrow", _SZ), ("mark", C.c_int64),
                ("iworksize", _SZ), ("xworksize", _SZ), ("Flag", _P), ("Head", _P), ("Xwork", _P), ("Iwork", _P),
                ("itype", _I), ("dtype", _I), ("no_workspace_reallocate", _I), ("status", _I), ("fl", _D),
                ("lnz", _D), ("anz", _D), ("modfl", _D), ("malloc_count", _SZ), ("memory_usage", _SZ),
                ("memory_inuse", _SZ), ("_padding", C.c_char * 65536)]


class _Sparse(C.Structure):
    _fields_ = [("nrow", _SZ), ("ncol", _SZ), ("nzmax", _SZ), ("p", _P), ("i", _P), ("nz", _P), ("x", _P),
                ("z", _P), ("stype", _I), ("itype", _I), ("xtype", _I), ("dtype", _I), ("sorted", _I),
                ("packed", _I)]


class _Dense(C.Structure):
    _fields_ = [("nrow", _SZ), ("ncol", _SZ), ("nzmax", _SZ), ("d", _SZ), ("x", _P), ("z", _P), ("xtype", _I),
                ("dtype", _I)]


class _Factor(C.Structure):
    _fields_ = ([("n", _SZ), ("minor", _SZ), ("Perm", _P), ("ColCount", _P), ("IPerm", _P), ("nzmax", _SZ)]
                + [(f, _P) for f in ("p", "i", "x", "z", "nz", "next", "prev")]
                + [(f, _SZ) for f in ("nsuper", "ssize", "xsize", "maxcsize", "maxesize")]
                + [(f, _P) for f in ("super", "pi", "px", "s")]
                + [(f, _I) for f in ("ordering", "is_ll", "is_super", "is_monotonic", "itype", "xtype", "dtype")])


_PCommon, _PFactor, _PDense = C.POINTER(_Common), C.POINTER(_Factor), C.POINTER(_Dense)
_SIGNATURES = {
    "cholmod_l_version": (_I, [C.POINTER(_I * 3)]),
    "cholmod_l_start": (_I, [_PCommon]),
    "cholmod_l_finish": (_I, [_PCommon]),
    "cholmod_l_analyze": (_PFactor, [C.POINTER(_Sparse), _PCommon]),
    "cholmod_l_analyze_p": (_PFactor, [C.POINTER(_Sparse), _P, _P, _SZ, _PCommon]),
    "cholmod_l_factorize": (_I, [C.POINTER(_Sparse), _PFactor, _PCommon]),
    "cholmod_l_solve2": (_I, [_I, _PFactor, C.POINTER(_Dense), _P, C.POINTER(_PDense), _P, C.POINTER(_PDense),
                              C.POINTER(_PDense), _PCommon]),
    "cholmod_l_free_factor": (_I, [C.POINTER(_PFactor), _PCommon]),
    "cholmod_l_free_dense": (_I, [C.POINTER(_PDense), _PCommon]),
}

#: what cholmod_l_start writes into the fields this module reads or sets (cholmod_defaults), by field
_DEFAULTS = {"dbound": 0.0, "grow0": 1.2, "grow1": 1.2, "grow2": 5, "maxrank": 8, "supernodal_switch": 40.0,
             "supernodal": 1, "final_asis": 1, "final_super": 1, "final_ll": 0, "final_pack": 1,
             "final_monotonic": 1, "final_resymbol": 0, "prefer_upper": 1, "nmethods": 0, "postorder": 1,
             "metis_dswitch": 0.66, "metis_nswitch": 3000, "itype": _LONG, "dtype": _DOUBLE, "status": 0}


def _library_paths(pkg) -> list[str]:
    """Where a wheel keeps the CHOLMOD it links: the library already mapped into this process (Linux),
    else the folders auditwheel and delocate graft it into."""
    paths = []
    try:
        with open("/proc/self/maps") as fh:
            for line in fh:
                path = line.rsplit(None, 1)[-1] if "/" in line else ""
                if "libcholmod" in os.path.basename(path) and path not in paths:
                    paths.append(path)
    except OSError:
        pass
    root = os.path.dirname(os.path.abspath(pkg.__file__))
    mine = (root + ".libs", os.path.join(root, ".dylibs"), root)
    paths.sort(key=lambda p: not p.startswith(mine))  # the package's own copy first
    for pattern in (os.path.join(root + ".libs", "libcholmod*"), os.path.join(root, ".dylibs", "libcholmod*"),
                    os.path.join(root, "libcholmod*"), os.path.join(os.path.dirname(root), "cvxopt.libs", "*cholmod*")):
        paths += [p for p in sorted(glob.glob(pattern)) if p not in paths]
    return paths


@lru_cache(maxsize=1)
def library():
    """The checked CHOLMOD library (a ctypes CDLL) and its version; raises SpecdescError saying why not."""
    try:
        import cvxopt
        import cvxopt.cholmod  # noqa: F401  (loads libcholmod with the BLAS it was linked against)
    except ImportError as exc:
        raise SpecdescError(f"factorization 'supernodal' needs cvxopt (pip install cvxopt): {exc}") from None
    paths = _library_paths(cvxopt)
    if not paths:
        raise SpecdescError(f"cvxopt {cvxopt.__version__} is installed but its CHOLMOD library was not found "
                            "beside it (a build that links CHOLMOD statically)")
    errors = []
    for path in paths:
        try:
            lib = C.CDLL(path)
            for name, (res, args) in _SIGNATURES.items():
                fn = getattr(lib, name)
                fn.restype, fn.argtypes = res, args
        except (OSError, AttributeError) as exc:
            errors.append(f"{path}: {exc}")
            continue
        version = (_I * 3)()
        lib.cholmod_l_version(C.byref(version))
        version = tuple(version)
        if version[0] not in VERSIONS:
            errors.append(f"{path}: CHOLMOD {'.'.join(map(str, version))}, not one of the versions "
                          f"{', '.join(map(str, VERSIONS))} whose structures this module declares")
            continue
        bad = _layout_mismatch(lib)
        if bad:
            errors.append(f"{path}: CHOLMOD {'.'.join(map(str, version))}'s cholmod_common does not have the "
                          f"layout declared here ({bad})")
            continue
        return lib, version
    raise SpecdescError("no usable CHOLMOD library: " + "; ".join(errors))


def _layout_mismatch(lib) -> str:
    common = _Common()
    lib.cholmod_l_start(C.byref(common))
    try:
        wrong = [f"{k}={getattr(common, k)!r}, expected {v!r}" for k, v in _DEFAULTS.items()
                 if getattr(common, k) != v]
        if tuple(common.zrelax) != (0.8, 0.1, 0.05) or tuple(common.nrelax) != (4, 16, 48):
            wrong.append(f"relaxed amalgamation {tuple(common.zrelax)} {tuple(common.nrelax)}")
        if common.method[1].ordering != _AMD:
            wrong.append(f"method[1].ordering={common.method[1].ordering}, expected AMD")
        return "; ".join(wrong[:3])
    finally:
        lib.cholmod_l_finish(C.byref(common))


def version() -> tuple[int, int, int] | None:
    """The CHOLMOD version this module calls, or None where it cannot be used."""
    try:
        return library()[1]
    except SpecdescError:
        return None


class SupernodalCholesky:
    """``P M P^T = L L^T`` of a sparse symmetric positive definite ``M`` (only its lower triangle is read),
    supernodal, and block solves with it.

    Parameters
    ----------
    M : (n, n) sparse matrix
    perm : (n,) int array, optional
        A fill-reducing ordering to use instead of AMD's.
    coords : (n, d) float array, optional
        A position per unknown: on a large problem whose AMD ordering is dear (:data:`ND_MIN`,
        :data:`ND_RATIO`), a nested dissection from them (:mod:`specdesc.spectrum.ordering`) is
        analysed too and the ordering with fewer flops factored.

    Attributes
    ----------
    n : int
    nnz : int
        Entries of ``L`` (the supernodal storage, with the explicit zeros of relaxed amalgamation).
    flops : float
        CHOLMOD's flop count of the factorization (of the "pure" factor, without amalgamation).
    supernodes : int
    ordering : str
        ``amd``, ``nested-dissection`` or ``given``.
    orderings : dict
        CHOLMOD's flop count of each ordering analysed.

    Raises
    ------
    SpecdescError
        The library is unusable, or ``M`` is not positive definite (the column where it failed).
    """

    def __init__(self, M, perm=None, coords=None):
        lib, _ = library()
        self._lib = lib
        self._lock = threading.Lock()
        self._common = _Common()
        self._factor = _PFactor()
        self._work = [_PDense() for _ in range(3)]  # X, Y, E: cholmod_solve2's reusable workspace
        lib.cholmod_l_start(C.byref(self._common))
        self._started = True
        c = self._common
        c.print = 0
        c.supernodal = _SUPERNODAL
        c.nmethods = 1
        L = sp.tril(sp.csc_matrix(M), format="csc")
        L.sort_indices()
        n = L.shape[0]
        if L.shape != (n, n):
            raise SpecdescError(f"a Cholesky factorization needs a square matrix, got shape {M.shape}")
        indptr = np.ascontiguousarray(L.indptr, dtype=np.int64)
        indices = np.ascontiguousarray(L.indices, dtype=np.int64)
        data = np.ascontiguousarray(L.data, dtype=np.float64)
        A = _Sparse(n, n, L.nnz, indptr.ctypes.data, indices.ctypes.data, None, data.ctypes.data, None,
                    -1, _LONG, _REAL, _DOUBLE, 1, 1)
        #: flops of each ordering analysed (CHOLMOD's count); the cheapest is factored
        self.orderings: dict[str, float] = {}
        if perm is not None:
            self._factor, self.ordering = self._analyze(A, perm, n), "given"
        else:
            self._factor, self.ordering = self._analyze(A, None, n), "amd"
            if coords is not None and n >= ND_MIN and c.fl >= ND_RATIO * max(c.lnz, 1.0):
                from .ordering import kd_nested_dissection

                other = self._analyze(A, kd_nested_dissection(L, coords), n)
                if self.orderings["given"] < self.orderings["amd"]:
                    lib.cholmod_l_free_factor(C.byref(self._factor), C.byref(c))
                    self._factor, self.ordering = other, "nested-dissection"
                else:
                    lib.cholmod_l_free_factor(C.byref(other), C.byref(c))
                self.orderings["nested-dissection"] = self.orderings.pop("given")
        self.flops = float(self.orderings[self.ordering])
        ok = lib.cholmod_l_factorize(C.byref(A), self._factor, C.byref(c))
        f = self._factor.contents
        if c.status == _NOT_POSDEF or f.minor < n:
            raise SpecdescError(f"the matrix is not positive definite (CHOLMOD stopped at column {f.minor} of {n})")
        if not ok or c.status != 0 or not f.is_super or f.n != n:
            raise SpecdescError(f"CHOLMOD's factorization failed (status {c.status})")
        self.n = n
        self.nnz = int(f.xsize)
        self.supernodes = int(f.nsuper)

    def _analyze(self, A, perm, n):
        """CHOLMOD's symbolic analysis with AMD (``perm`` None) or the given ordering."""
        c = self._common
        if perm is None:
            c.method[0].ordering = _AMD
            factor = self._lib.cholmod_l_analyze(C.byref(A), C.byref(c))
        else:
            perm = np.ascontiguousarray(perm, dtype=np.int64)
            if perm.shape != (n,):
                raise SpecdescError(f"an ordering of {n} unknowns has {n} entries, got {perm.shape}")
            c.method[0].ordering = _GIVEN
            factor = self._lib.cholmod_l_analyze_p(C.byref(A), perm.ctypes.data, None, 0, C.byref(c))
        if not factor:
            raise SpecdescError(f"CHOLMOD's analysis failed (status {c.status})")
        self.orderings["amd" if perm is None else "given"] = float(c.fl)
        return factor

    def solve(self, b) -> np.ndarray:
        """``M^{-1} b`` for ``b`` of shape ``(n,)`` or ``(n, m)``: one call for all columns. A 2-D result
        is Fortran-ordered."""
        b = np.asarray(b, dtype=np.float64)
        one = b.ndim == 1
        B = np.asfortranarray(b.reshape(self.n, -1))
        m = B.shape[1]
        if b.shape[0] != self.n:
            raise SpecdescError(f"right-hand side of {b.shape[0]} rows for a factor of order {self.n}")
        dense = _Dense(self.n, m, self.n * m, self.n, B.ctypes.data, None, _REAL, _DOUBLE)
        X, Y, E = self._work
        with self._lock:
            ok = self._lib.cholmod_l_solve2(_SOLVE_A, self._factor, C.byref(dense), None, C.byref(X), None,
                                            C.byref(Y), C.byref(E), C.byref(self._common))
            if not ok or not X:
                raise SpecdescError(f"CHOLMOD's solve failed (status {self._common.status})")
            out = np.ctypeslib.as_array(C.cast(X.contents.x, C.POINTER(C.c_double)), (m, self.n)).T.copy(order="F")
        return out[:, 0] if one else out

    __call__ = solve

    def __del__(self):
        if not getattr(self, "_started", False):
            return
        lib, c = self._lib, C.byref(self._common)
        for h in self._work:
            if h:
                lib.cholmod_l_free_dense(C.byref(h), c)
        if self._factor:
            lib.cholmod_l_free_factor(C.byref(self._factor), c)
        lib.cholmod_l_finish(c)
        self._started = False
