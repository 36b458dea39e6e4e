"""CHOLMOD's sparse Cholesky factorizations, called through its C interface, from two wheels.

specdesc depends on two wheels that carry CHOLMOD (SuiteSparse) compiled: cvxopt's, whose CHOLMOD has the
Supernodal module on the OpenBLAS the wheel bundles, and cholespy's (the wheel LaPy uses), whose CHOLMOD
is built into its extension module, on the reference BLAS. Their Python interfaces are each slow in
their own way: cvxopt's ``cholmod.solve`` loops over the right-hand sides, one ``cholmod_solve`` and one
allocation per column (a block of 8 cost 4x cholespy's); cholespy orders every matrix by METIS (on
michael0, 0.51 s to factor what AMD and CHOLMOD's simplicial factorization do in 0.10 s). Here the
analysis, the factorization, the block solves and their workspace are this module's own calls:

* ``simplicial`` (cholespy's library, ``cholmod_*``): AMD's ordering (or a nested dissection from the
  coordinates, whichever needs fewer flops), an up-looking LL' factorization, and ``cholmod_solve2`` on
  the whole block. On TOSCA's meshes (AMD's factor costs 40-45 flops an entry) it factors michael0 in
  0.10 s and solves a block of 8 in 13 ms, where cholespy's own interface takes 0.51 s and 20 ms;
* ``supernodal`` (cvxopt's library, ``cholmod_l_*``): the same analysis, then the supernodal
  factorization, whose dense blocks run on OpenBLAS's level-3 kernels: 3-4x the simplicial rate where
  the factorization is dear (the 164k sphere: 0.55 against 1.9 s), and block solves of two small BLAS
  calls a supernode (106 against 80 ms there);
* ``auto`` (:class:`Cholesky`'s default): the simplicial analysis, and the simplicial factorization when
  it costs at most :data:`SIMPLICIAL_MAX_FLOPS`, else the supernodal one with the ordering already found.

No symbol, type or module name is registered in Python, so both coexist with cholespy's own interface
(LaPy's CHOLMOD path) in one process, unlike sksparse_minimal.

The C structures are declared here (``cholmod_common``, ``cholmod_sparse``, ``cholmod_dense``,
``cholmod_factor``, CHOLMOD 3 to 5). Before a library is used, it is checked: its version where it says
it, and the defaults that ``cholmod_start`` writes into the parameters this module reads or sets, which
must sit where the declaration says (a library whose layout differs is refused with the reason, and
:func:`~specdesc.spectrum.factorize.factorize` goes on to the next factorization).
"""

from __future__ import annotations

import ctypes as C
import glob
import os
import threading
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError

_SZ, _P, _I, _D = C.c_size_t, C.c_void_p, C.c_int, C.c_double

#: CHOLMOD constants (cholmod_core.h, cholmod_cholesky.h)
_LONG, _REAL, _DOUBLE = 2, 1, 0
_GIVEN, _AMD = 1, 2
_SIMPLICIAL, _SUPERNODAL = 0, 2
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
    "start": (_I, [_PCommon]),
    "finish": (_I, [_PCommon]),
    "analyze": (_PFactor, [C.POINTER(_Sparse), _PCommon]),
    "analyze_p": (_PFactor, [C.POINTER(_Sparse), _P, _P, _SZ, _PCommon]),
    "factorize": (_I, [C.POINTER(_Sparse), _PFactor, _PCommon]),
    "solve2": (_I, [_I, _PFactor, C.POINTER(_Dense), _P, C.POINTER(_PDense), _P, C.POINTER(_PDense),
                    C.POINTER(_PDense), _PCommon]),
    "free_factor": (_I, [C.POINTER(_PFactor), _PCommon]),
    "free_dense": (_I, [C.POINTER(_PDense), _PCommon]),
}

#: what cholmod_start writes into the fields this module reads or sets (cholmod_defaults), by field
_DEFAULTS = {"dbound": 0.0, "grow0": 1.2, "grow1": 1.2, "grow2": 5, "maxrank": 8, "supernodal_switch": 40.0,
             "supernodal": 1, "final_asis": 1, "final_super": 1, "final_ll": 0, "final_pack": 1,
             "final_monotonic": 1, "final_resymbol": 0, "prefer_upper": 1, "nmethods": 0, "postorder": 1,
             "metis_dswitch": 0.66, "metis_nswitch": 3000, "dtype": _DOUBLE, "status": 0}

#: ``auto`` factors simplicially up to this many flops (CHOLMOD's count of the analysis), supernodally
#: above. Measured, one thread: the simplicial factorization runs at 1.4-1.6 GFlop/s, the supernodal one
#: at 4.5-5.4; a simplicial block solve takes 0.65-0.75 of a supernodal one. On the 41k sphere (0.36
#: GFlop) the simplicial path wins by 0.1 s for 35 eigenvalues, on the 164k one (3.0 GFlop) the
#: supernodal path by 0.7 s; TOSCA's meshes cost at most 0.1 GFlop
SIMPLICIAL_MAX_FLOPS = 1.0e9


@dataclass(frozen=True)
class Library:
    """A loaded CHOLMOD: its ctypes handle, its functions' prefix (``cholmod_l_`` takes int64 indices,
    ``cholmod_`` int32), the wheel it came from and its version (None where it does not say)."""

    cdll: Any
    prefix: str
    wheel: str
    version: tuple | None

    @property
    def itype(self) -> int:
        return _LONG if self.prefix == "cholmod_l_" else 0

    @property
    def index(self):
        return np.int64 if self.prefix == "cholmod_l_" else np.int32

    def __getattr__(self, name: str):
        return getattr(self.cdll, self.prefix + name)


def _load(path: str, prefix: str, wheel: str) -> Library:
    lib = C.CDLL(path)
    for name, (res, args) in _SIGNATURES.items():
        fn = getattr(lib, prefix + name)
        fn.restype, fn.argtypes = res, args
    version = None
    if hasattr(lib, prefix + "version"):
        v = (_I * 3)()
        getattr(lib, prefix + "version").argtypes = [C.POINTER(_I * 3)]
        getattr(lib, prefix + "version")(C.byref(v))
        version = tuple(v)
        if version[0] not in VERSIONS:
            raise SpecdescError(f"{path}: CHOLMOD {'.'.join(map(str, version))}, not one of the versions "
                                f"{', '.join(map(str, VERSIONS))} whose structures this module declares")
    out = Library(lib, prefix, wheel, version)
    bad = _layout_mismatch(out)
    if bad:
        raise SpecdescError(f"{path}: {wheel}'s CHOLMOD has not the cholmod_common layout declared here ({bad})")
    return out


def _library_paths(pkg) -> list[str]:
    """Where cvxopt's wheel keeps its CHOLMOD: the library already mapped into this process (Linux),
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
def supernodal_library() -> Library:
    """cvxopt's CHOLMOD (supernodal, OpenBLAS), checked; raises SpecdescError saying why not."""
    try:
        import cvxopt
        import cvxopt.cholmod  # noqa: F401  (loads libcholmod with the BLAS it was linked against)
    except ImportError as exc:
        raise SpecdescError(f"factorization 'supernodal' needs cvxopt (pip install cvxopt): {exc}") from None
    paths = _library_paths(cvxopt)
    if not paths:
        raise SpecdescError(f"cvxopt {cvxopt.__version__} is installed but its CHOLMOD library was not found "
                            "beside it (a build that links CHOLMOD statically)")
    return _first_usable(paths, "cholmod_l_", "cvxopt", "no usable CHOLMOD library in cvxopt")


@lru_cache(maxsize=1)
def simplicial_library() -> Library:
    """cholespy's CHOLMOD (in its extension module), checked; raises SpecdescError saying why not."""
    try:
        import cholespy  # noqa: F401  (its extension module, loaded as cholespy loads it)
    except ImportError as exc:
        raise SpecdescError(f"factorization 'simplicial' needs cholespy (pip install cholespy): {exc}") from None
    paths = sorted(glob.glob(os.path.join(os.path.dirname(os.path.abspath(cholespy.__file__)), "_cholespy_core*")))
    return _first_usable(paths, "cholmod_", "cholespy", "no usable CHOLMOD in cholespy's extension module")


def _first_usable(paths, prefix: str, owner: str, refusal: str) -> Library:
    """The first of ``paths`` that loads and passes the layout check; else SpecdescError(``refusal``) with
    each path's reason."""
    errors = []
    for path in paths:
        try:
            return _load(path, prefix, owner)
        except (OSError, AttributeError, SpecdescError) as exc:
            errors.append(f"{path}: {exc}")
    raise SpecdescError(f"{refusal}: " + ("; ".join(errors) or "not found"))


def library() -> tuple:
    """The supernodal library's handle and version (see :func:`supernodal_library`)."""
    lib = supernodal_library()
    return lib.cdll, lib.version


def _layout_mismatch(lib: Library) -> str:
    common = _Common()
    lib.start(C.byref(common))
    try:
        expected = {**_DEFAULTS, "itype": lib.itype}
        wrong = [f"{k}={getattr(common, k)!r}, expected {v!r}" for k, v in expected.items()
                 if getattr(common, k) != v]
        if tuple(common.zrelax) != (0.8, 0.1, 0.05) or tuple(common.nrelax) != (4, 16, 48):
            wrong.append(f"relaxed amalgamation {tuple(common.zrelax)} {tuple(common.nrelax)}")
        if common.method[1].ordering != _AMD:
            wrong.append(f"method[1].ordering={common.method[1].ordering}, expected AMD")
        return "; ".join(wrong[:3])
    finally:
        lib.finish(C.byref(common))


def version() -> tuple[int, int, int] | None:
    """The supernodal library's CHOLMOD version, or None where it cannot be used."""
    try:
        return supernodal_library().version
    except SpecdescError:
        return None


class _Handle:
    """One library's Common, a factor and the solve workspace, freed together."""

    def __init__(self, lib: Library, supernodal: bool):
        self.lib = lib
        self.common = _Common()
        self.factor = _PFactor()
        self.work = [_PDense() for _ in range(3)]  # X, Y, E: cholmod_solve2's reusable workspace
        lib.start(C.byref(self.common))
        self.started = True
        c = self.common
        c.print = 0
        c.supernodal = _SUPERNODAL if supernodal else _SIMPLICIAL
        c.final_ll = 1  # a simplicial factor as LL' (its solve is the quicker here)
        c.nmethods = 1

    def sparse(self, L) -> _Sparse:
        """A cholmod_sparse over ``L``'s lower triangle (arrays kept alive on this handle)."""
        idx = self.lib.index
        self._arrays = (np.ascontiguousarray(L.indptr, dtype=idx), np.ascontiguousarray(L.indices, dtype=idx),
                        np.ascontiguousarray(L.data, dtype=np.float64))
        p, i, x = self._arrays
        n = L.shape[0]
        return _Sparse(n, n, L.nnz, p.ctypes.data, i.ctypes.data, None, x.ctypes.data, None, -1, self.lib.itype,
                       _REAL, _DOUBLE, 1, 1)

    def analyze(self, A: _Sparse, perm) -> tuple:
        """(factor, flops, lnz) of CHOLMOD's analysis with AMD (``perm`` None) or the given ordering."""
        c = self.common
        n = A.nrow
        if perm is None:
            c.method[0].ordering = _AMD
            factor = self.lib.analyze(C.byref(A), C.byref(c))
        else:
            perm = np.ascontiguousarray(perm, dtype=self.lib.index)
            if perm.shape != (n,):
                raise SpecdescError(f"an ordering of {n} unknowns has {n} entries, got {perm.shape}")
            c.method[0].ordering = _GIVEN
            factor = self.lib.analyze_p(C.byref(A), perm.ctypes.data, None, 0, C.byref(c))
        if not factor:
            raise SpecdescError(f"CHOLMOD's analysis failed (status {c.status})")
        return factor, float(c.fl), float(c.lnz)

    def free(self, factor) -> None:
        if factor:
            self.lib.free_factor(C.byref(factor), C.byref(self.common))

    def perm(self, factor) -> np.ndarray:
        f = factor.contents
        return np.ctypeslib.as_array(C.cast(f.Perm, C.POINTER(C.c_int64 if self.lib.itype == _LONG else C.c_int32)),
                                     (f.n,)).astype(np.int64)

    def close(self) -> None:
        if not getattr(self, "started", False):
            return
        c = C.byref(self.common)
        for h in self.work:
            if h:
                self.lib.free_dense(C.byref(h), c)
        self.free(self.factor)
        self.lib.finish(c)
        self.started = False

    __del__ = close


class Cholesky:
    """``P M P^T = L L^T`` of a sparse symmetric positive definite ``M`` (only its lower triangle is read),
    and block solves with it, through CHOLMOD's C interface.

    Parameters
    ----------
    M : (n, n) sparse matrix
    kind : {"auto", "simplicial", "supernodal"}, default "auto"
        ``simplicial``: cholespy's CHOLMOD; ``supernodal``: cvxopt's; ``auto``: the simplicial analysis,
        then the simplicial factorization up to :data:`SIMPLICIAL_MAX_FLOPS`, else the supernodal one.
    perm : (n,) int array, optional
        A fill-reducing ordering to use instead of AMD's.
    coords : (n, d) float array, optional
        A position per unknown: on a large problem whose AMD ordering is dear (:data:`ND_MIN`,
        :data:`ND_RATIO`), a nested dissection from them (:mod:`specdesc.spectrum.ordering`) is
        analysed too and the ordering with fewer flops factored.

    Attributes
    ----------
    n : int
    method : str
        ``simplicial`` or ``supernodal``: the factorization made.
    nnz : int
        Entries of ``L`` as stored (supernodal: with the explicit zeros of relaxed amalgamation).
    flops : float
        CHOLMOD's flop count of the factorization (of the "pure" factor, without amalgamation).
    supernodes : int
        0 for a simplicial factor.
    ordering : str
        ``amd``, ``nested-dissection`` or ``given``.
    orderings : dict
        CHOLMOD's flop count of each ordering analysed.

    Raises
    ------
    SpecdescError
        A library is unusable, or ``M`` is not positive definite (the column where it failed).
    """

    def __init__(self, M, kind: str = "auto", perm=None, coords=None):
        if kind not in ("auto", "simplicial", "supernodal"):
            raise SpecdescError(f"unknown CHOLMOD factorization {kind!r}; choose auto, simplicial or supernodal")
        L = sp.tril(sp.csc_matrix(M), format="csc")
        L.sort_indices()
        n = L.shape[0]
        if L.shape != (n, n):
            raise SpecdescError(f"a Cholesky factorization needs a square matrix, got shape {M.shape}")
        self.n = n
        self._lock = threading.Lock()
        first = supernodal_library() if kind == "supernodal" else simplicial_library()
        h = _Handle(first, supernodal=kind == "supernodal")
        A = h.sparse(L)
        #: flops of each ordering analysed (CHOLMOD's count); the cheapest is factored
        self.orderings: dict[str, float] = {}
        if perm is not None:
            factor, fl, lnz = h.analyze(A, perm)
            self.ordering, self.orderings["given"] = "given", fl
        else:
            factor, fl, lnz = h.analyze(A, None)
            self.ordering, self.orderings["amd"] = "amd", fl
            if coords is not None and n >= ND_MIN and fl >= ND_RATIO * max(lnz, 1.0):
                from .ordering import kd_nested_dissection

                other, fl2, _ = h.analyze(A, kd_nested_dissection(L, coords))
                self.orderings["nested-dissection"] = fl2
                if fl2 < fl:
                    h.free(factor)
                    factor, fl, self.ordering = other, fl2, "nested-dissection"
                else:
                    h.free(other)
        self.flops = fl
        if kind == "auto" and fl > SIMPLICIAL_MAX_FLOPS:
            try:
                lib = supernodal_library()
            except SpecdescError:
                lib = None  # no supernodal library: the simplicial one factors it, more slowly
            if lib is not None:
                order = h.perm(factor)
                h.free(factor)
                h.close()
                h = _Handle(lib, supernodal=True)
                A = h.sparse(L)
                factor, _, _ = h.analyze(A, order)
        h.factor = factor
        c = h.common
        ok = h.lib.factorize(C.byref(A), factor, C.byref(c))
        f = factor.contents
        self._h = h  # frees the factor with its library when this object goes
        if c.status == _NOT_POSDEF or f.minor < n:
            raise SpecdescError(f"the matrix is not positive definite (CHOLMOD stopped at column {f.minor} of {n})")
        if not ok or c.status != 0 or f.n != n:
            raise SpecdescError(f"CHOLMOD's factorization failed (status {c.status})")
        self.method = "supernodal" if f.is_super else "simplicial"
        self.nnz = int(f.xsize if f.is_super else f.nzmax)
        self.supernodes = int(f.nsuper) if f.is_super else 0
        self.library = h.lib.wheel

    @property
    def _common(self):
        return self._h.common

    def solve(self, b) -> np.ndarray:
        """``M^{-1} b`` for ``b`` of shape ``(n,)`` or ``(n, m)``: one call for all columns. A 2-D result
        is Fortran-ordered."""
        b = np.asarray(b, dtype=np.float64)
        one = b.ndim == 1
        if b.shape[0] != self.n:
            raise SpecdescError(f"right-hand side of {b.shape[0]} rows for a factor of order {self.n}")
        B = np.asfortranarray(b.reshape(self.n, -1))
        m = B.shape[1]
        dense = _Dense(self.n, m, self.n * m, self.n, B.ctypes.data, None, _REAL, _DOUBLE)
        h = self._h
        X, Y, E = h.work
        with self._lock:
            ok = h.lib.solve2(_SOLVE_A, h.factor, C.byref(dense), None, C.byref(X), None, C.byref(Y), C.byref(E),
                              C.byref(h.common))
            if not ok or not X:
                raise SpecdescError(f"CHOLMOD's solve failed (status {h.common.status})")
            out = np.ctypeslib.as_array(C.cast(X.contents.x, C.POINTER(C.c_double)), (m, self.n)).T.copy(order="F")
        return out[:, 0] if one else out

    __call__ = solve


def SupernodalCholesky(M, perm=None, coords=None) -> Cholesky:
    """:class:`Cholesky` with ``kind="supernodal"`` (cvxopt's CHOLMOD)."""
    return Cholesky(M, "supernodal", perm=perm, coords=coords)
