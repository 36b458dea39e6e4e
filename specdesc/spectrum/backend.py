"""The eigen-backend: the only code in specdesc that calls an eigensolver.

``eigensolve(A, B, k)`` returns the ``k`` smallest eigenvalues of ``A x = lambda B x`` in ascending
order (and B-orthonormal eigenvectors when asked), for ``A`` symmetric positive semidefinite and
``B`` symmetric positive definite.

Method
------
* Small problems go to LAPACK (``scipy.linalg.eigh``), exact and fast there: up to
  :data:`DENSE_MIN` vertices always, up to :data:`DENSE_MAX` while ``n <= DENSE_PER_EIGENVALUE * k``
  (:func:`dense_wins`).
* Larger ones use shift-invert with the shift ``sigma = -1e-8 * mean(diag A / diag B)``, just below
  zero relative to the matrices' own scale, over a sparse Cholesky factorization of
  ``A - sigma B``: CHOLMOD's supernodal factorization with block solves
  (:mod:`specdesc.spectrum.cholmod`, the library cvxopt's wheel ships), else scikit-sparse's CHOLMOD
  where it is installed, else cholespy's (the wheel LaPy uses too), SuperLU as the last resort; any of
  them by ``factorization=`` or ``SPECDESC_FACTORIZATION`` (:func:`factorize`). All of these share a
  process with LaPy; sksparse_minimal's CHOLMOD, only on request, does not.
* ``method="block"`` (the default when ``B`` is diagonal, i.e. a lumped mass): the symmetric
  operator ``S = B^1/2 (A - sigma B)^-1 B^1/2`` goes to the block Lanczos of
  :mod:`specdesc.spectrum.lanczos` (blocks of 8 columns, multi-right-hand-side solves,
  level-3 BLAS orthogonalization). When every connected component's constant vector is an exact
  null vector of ``A`` (any Laplacian), those vectors are locked out of the basis, so that the
  huge Ritz values ``1/|sigma|`` of the zero modes never enter the projected matrix. If it does
  not converge, ARPACK takes over.
* ``method="arpack"`` (and any non-diagonal ``B``): ARPACK through ``scipy.sparse.linalg.eigsh``,
  the reference the tests compare the block solver with.
* Either solver can miss copies of a repeated eigenvalue: ARPACK now and then one copy, the block
  Lanczos those beyond its block size (8; an icosphere's largest exact multiplicity is 5). The
  solve asks for ``k + margin`` eigenpairs and keeps ``k``; with ``check=True`` the count is
  verified by Sylvester's law of inertia (:func:`count_below`) at a spectral gap past ``k`` and
  the solve is retried with a doubled margin (and doubled block) on a mismatch.
* The ``n_zero`` smallest eigenvalues (one per connected component, counted by the caller from
  the graph) are set to exactly zero.
* A fixed start (vector or block) makes results repeatable; BLAS and OpenMP run single-threaded
  during a solve (parallelism belongs across shapes).
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass, fields, replace

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import LinearOperator, eigsh

from ..errors import SpecdescError
from .factorize import FACTORIZATIONS, factorize
from .inertia import count_below, inertia_consistent  # noqa: F401  (count_below: part of the backend's API)
from .lanczos import LanczosInfo, LanczosSettings, block_lanczos

log = logging.getLogger(__name__)

#: problems up to this size are solved densely whatever k
DENSE_MIN = 200
#: and none above this size
DENSE_MAX = 1200
#: between the two, densely while n <= this times k: LAPACK's cost grows as n^3 whatever k, the sparse
#: solver's with k. Measured (single-threaded, the synthetic set's tubes, 350-1,650 vertices, LAPACK on
#: the standard form of a diagonal-mass problem): the two cost the same near n = 750-800 for k = 67
#: (cShape-DNA's cotangent solve: 53 against 51 ms at 700-799 vertices) and n = 450-500 for k = 34
#: (LESI's graph solve); at 1,200-1,299 vertices the sparse path took 51 ms against LAPACK's 206 ms
#: (k = 67) and 26 against 194 ms (k = 34)
DENSE_PER_EIGENVALUE = 12
#: relative shift below zero, times mean(diag A / diag B)
SIGMA_REL = 1e-8
#: what ``factorization="auto"`` means unless this environment variable names another
FACTORIZATION_ENV = "SPECDESC_FACTORIZATION"
METHODS = ("auto", "block", "arpack")
#: block size of the block Lanczos
BLOCK = 8
#: ... times this through a supernodal factor, whose block solves get cheaper per column as the block
#: widens (BLAS-3 on the supernodes): 655k-vertex sphere, 60 / 46 / 38 ms per column in blocks of 8 / 12
#: / 16, 164k 13.0 / 11.9 / 9.2 ms; a simplicial factor's cost per column is flat (41k: 2.2 ms from 4 to 24
#: columns). Whole solves, k = 35, medians of 2-3: 164k 4.92 / 4.62 / 4.72 s, 655k 21.0 / 20.0 / 22.0 s
#: (blocks of 8 / 12 / 16; wider blocks take more columns to converge: 200 / 192-204 / 240-256)
SUPERNODAL_BLOCK = 1.5
#: block Lanczos convergence: residual norm at most BLOCK_TOL times the Ritz value. Eigenvalue
#: errors go as the squared residual over the relative gap. Against ARPACK at machine precision on 16
#: TOSCA meshes (two per class), both operators, k = 34, 67 and 101: at most 3.8e-11 relative at 1e-5
#: (1.2e-12 at 1e-6), for 5-6% fewer solves than at 1e-6 and 10-15% fewer than at 1e-7.
BLOCK_TOL = 1e-5
#: the same when eigenvectors are wanted: their error goes as the residual itself
BLOCK_TOL_VECTORS = 1e-9
#: second Gram-Schmidt pass only for blocks that the first pass shrank by more than this factor:
#: keeps the basis orthogonal to ~1e-14 (measured on TOSCA and spheres) for half the passes
BLOCK_REORTH = 10.0


@dataclass
class SolveInfo:
    """How one solve went: method, factorization (and its fill-reducing ordering, where it says),
    shift, solves, margin, checks.

    ``n_solves`` counts right-hand sides solved with the factor; ``block`` is how many were
    solved per call (1 for ARPACK), so ``n_solves / block`` factor calls were made. ``fallback``
    says that the block Lanczos gave up and ARPACK finished the solve.

    Made empty and passed to :func:`eigensolve` (``info=``), which fills it in; the parameters are
    its fields.

    Parameters
    ----------
    method : str, default ""
        The solver used: ``"dense"`` (LAPACK), ``"block-lanczos"`` or ``"arpack"``.
    factorization : str, default ""
        The sparse factorization used (``"supernodal"``, ``"simplicial"``, ``"cholmod"``, ``"superlu"``,
        ...); empty for a dense solve.
    ordering : str, default ""
        The factorization's fill-reducing ordering (``"amd"``, ``"nested-dissection"``), where it says.
    sigma : float, default 0.0
        The shift of the shift-invert solve (0 for a dense solve).
    n_solves : int, default 0
        Right-hand sides solved with the factor.
    block : int, default 1
        Block size of the block Lanczos (1 for ARPACK).
    locked : int, default 0
        Zero modes locked out of the block Lanczos basis.
    margin : int, default 0
        Extra eigenpairs computed and discarded (of the last attempt).
    retries : int, default 0
        Retries after an inertia-check mismatch.
    inertia_checked : bool, default False
        Whether a count by Sylvester's law of inertia was made.
    fallback : bool, default False
        Whether ARPACK finished a solve the block Lanczos gave up on.

    Examples
    --------
    >>> from specdesc.mesh.shapes import torus
    >>> from specdesc.operators import get_operator
    >>> A, B = get_operator("cotangent").assemble(torus(40, 20), {"mass": "voronoi"})  # 800 vertices
    >>> info = SolveInfo()
    >>> _ = eigensolve(A, B, 8, info=info)
    >>> info.method, info.locked, info.sigma < 0, info.n_solves > 0
    ('block-lanczos', 1, True, True)
    """

    method: str = ""
    factorization: str = ""
    ordering: str = ""
    sigma: float = 0.0
    n_solves: int = 0
    block: int = 1
    locked: int = 0
    margin: int = 0
    retries: int = 0
    inertia_checked: bool = False
    fallback: bool = False


def default_margin(k: int, method: str = "arpack") -> int:
    """Extra eigenpairs requested beyond ``k`` (then discarded) to guard against missed copies.

    ARPACK grows its basis one vector at a time and needs a wide margin; the block Lanczos starts
    from ``BLOCK`` random directions, so any eigenvalue of multiplicity up to ``BLOCK`` is seen
    whole from the first step and a narrow margin does.
    """
    if method == "block":
        return max(2, k // 16)
    return max(5, k // 6)


@dataclass(frozen=True)
class SolverOptions:
    """How :func:`eigensolve` solves: one value, made once and passed on.

    Attributes
    ----------
    sigma : float, optional
        Shift (negative). Default :func:`default_sigma`, ``-SIGMA_REL * mean(diag A / diag B)``.
    margin : int, optional
        Extra eigenpairs computed and discarded; default :func:`default_margin`.
    check : bool, default False
        Verify by Sylvester's law of inertia that no eigenvalue below the returned ones was
        missed; retry with a doubled margin (``max_retries`` times) on a mismatch.
    factorization : {"auto", "supernodal", "cholmod", "cholespy", "sksparse_minimal", "superlu"}
        ``auto``: ``$SPECDESC_FACTORIZATION`` when set, else the first that works of supernodal
        (CHOLMOD's, through cvxopt's library), scikit-sparse's CHOLMOD, cholespy and SuperLU (see
        :func:`~specdesc.spectrum.factorize.factorize`).
    method : {"auto", "block", "arpack"}
        Sparse eigensolver. ``auto`` takes the block Lanczos when ``B`` is diagonal, else ARPACK.
    tol : float, default 0
        Relative tolerance. ARPACK: 0 is machine precision. Block Lanczos: the residual bound,
        0 meaning ``BLOCK_TOL`` (``BLOCK_TOL_VECTORS`` with ``vectors=True``).
    threads : int or None, default 1
        BLAS/OpenMP threads during the solve (None leaves them as they are).
    max_retries : int, default 3
    """

    sigma: float | None = None
    margin: int | None = None
    check: bool = False
    factorization: str = "auto"
    method: str = "auto"
    tol: float = 0.0
    threads: int | None = 1
    max_retries: int = 3

    @classmethod
    def of(cls, options: "SolverOptions | dict | None" = None, **overrides) -> "SolverOptions":
        """Options from a SolverOptions, a dict of its fields or None, with ``overrides``; an unknown
        name is an error listing the fields."""
        base = options if isinstance(options, SolverOptions) else cls(**_checked(dict(options or {})))
        return replace(base, **_checked(overrides)) if overrides else base


def _checked(kw: dict) -> dict:
    known = [f.name for f in fields(SolverOptions)]
    bad = sorted(set(kw) - set(known))
    if bad:
        raise SpecdescError(f"unknown solver option {', '.join(bad)}; the options: {', '.join(known)}")
    return kw


@dataclass(frozen=True)
class Problem:
    """One generalized eigenproblem ``A x = lambda B x`` as the solvers see it.

    Attributes
    ----------
    A, B : (n, n) scipy.sparse.csc_matrix, float64
    k : int
        Eigenvalues wanted, the zero modes included.
    n_vec : int
        Leading eigenvectors wanted (0 to ``k``).
    n_zero : int
        Exact zero eigenvalues (connected components), at most ``k``.
    coords : (n, d) float array or None
        A position per unknown (the shape's vertices or points), for the factorization's ordering.
    """

    A: sp.csc_matrix
    B: sp.csc_matrix
    k: int
    n_vec: int
    n_zero: int
    coords: np.ndarray | None = None

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @classmethod
    def of(cls, A, B, k: int, vectors: bool | int = False, n_zero: int | None = None, coords=None) -> "Problem":
        """The problem, checked: square matrices of one size, ``1 <= k <= n``; ``vectors`` True/False
        (all or none) or an int (that many leading ones); ``n_zero`` by default the connected
        components of ``A``'s sparsity graph; ``coords`` one row per unknown or None."""
        A = sp.csc_matrix(A, dtype=np.float64)
        B = sp.csc_matrix(B, dtype=np.float64)
        n = A.shape[0]
        if A.shape != (n, n) or B.shape != (n, n):
            raise SpecdescError(f"A and B must be square and of one size, got {A.shape} and {B.shape}")
        if not 1 <= k <= n:
            raise SpecdescError(f"asked for {k} eigenvalues of a problem of size {n}; at most {n} exist")
        n_vec = (k if vectors else 0) if isinstance(vectors, (bool, np.bool_)) else max(0, min(int(vectors), k))
        if n_zero is None:
            n_zero = connected_components(A, directed=False)[0]
        if coords is not None:
            coords = np.asarray(coords, dtype=np.float64)
            if coords.ndim != 2 or coords.shape[0] != n:
                raise SpecdescError(f"coords must have one row per unknown ({n}), got shape {coords.shape}")
        return cls(A, B, int(k), n_vec, min(int(n_zero), k), coords)


def eigensolve(A, B, k: int, *, vectors: bool | int = False, n_zero: int | None = None, coords=None,
               options: SolverOptions | dict | None = None, info: SolveInfo | None = None, **overrides):
    """The ``k`` smallest eigenpairs of ``A x = lambda B x``.

    Parameters
    ----------
    A : (n, n) sparse, symmetric positive semidefinite
    B : (n, n) sparse, symmetric positive definite
    k : int
        How many eigenvalues, the zero modes included; ``1 <= k <= n``.
    vectors : bool or int, default False
        Also return eigenvectors, B-orthonormal: all ``k`` (True) or the leading ``vectors`` ones
        (an int; the block solver then converges only those to the eigenvector tolerance).
    n_zero : int, optional
        Number of exact zero eigenvalues (connected components). Default: the connected
        components of A's sparsity graph.
    coords : (n, d) array, optional
        A position per unknown (a mesh's vertices): the factorization may order by them
        (:mod:`specdesc.spectrum.ordering`). Never changes the result beyond round-off.
    options : SolverOptions or dict, optional
        How to solve (shift, margin, inertia check, factorization, method, tolerance, threads).
    info : SolveInfo, optional
        Filled in with what the solve did.
    **overrides
        Fields of :class:`SolverOptions` (``factorization="superlu"``, ``check=True``) over ``options``.

    Returns
    -------
    evals : (k,) float64 array
        Ascending, the first ``n_zero`` exactly 0 (and round-off negatives after them set to 0).
    evecs : (n, n_vec) float64 array or None
        B-orthonormal eigenvectors of the first ``n_vec`` eigenvalues (``n_vec = k`` for
        ``vectors=True``, else ``min(vectors, k)``); None when none were asked for.

    Raises
    ------
    SpecdescError
        Matrices not square or not of one size, ``k`` out of range (the sparse path gives at most
        ``n - 2``), ``coords`` of the wrong shape, an unknown solver option, factorization or method,
        ``method="block"`` with a non-diagonal ``B``, a solver failure, eigenvalues still missing after
        the inertia check's retries, or an eigenvalue negative beyond round-off.

    References
    ----------
    .. [1] R. B. Lehoucq, D. C. Sorensen, C. Yang, *ARPACK Users' Guide: Solution of Large-Scale
       Eigenvalue Problems with Implicitly Restarted Arnoldi Methods*, SIAM, 1998.
    .. [2] G. H. Golub, R. Underwood, "The block Lanczos method for computing eigenvalues", in
       *Mathematical Software III* (J. R. Rice, ed.), Academic Press, 361-377, 1977.
    .. [3] Y. Chen, T. A. Davis, W. W. Hager, S. Rajamanickam, "Algorithm 887: CHOLMOD, supernodal
       sparse Cholesky factorization and update/downdate", ACM Transactions on Mathematical Software
       35(3), 2008.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> from specdesc.operators import get_operator
    >>> A, B = get_operator("cotangent").assemble(icosphere(1), {"mass": "voronoi"})
    >>> evals, evecs = eigensolve(A, B, 6, vectors=3)
    >>> [round(float(x), 4) for x in evals], evecs.shape
    ([0.0, 2.0, 2.0, 2.0, 5.488, 5.488], (42, 3))
    >>> bool(np.allclose(evecs.T @ B @ evecs, np.eye(3)))  # B-orthonormal
    True
    >>> try:
    ...     eigensolve(A, B, 50)
    ... except SpecdescError as e:
    ...     print(e)
    asked for 50 eigenvalues of a problem of size 42; at most 42 exist
    """
    opts = SolverOptions.of(options, **overrides)
    info = info if info is not None else SolveInfo()
    prob = Problem.of(A, B, k, vectors, n_zero, coords)
    factorization = opts.factorization
    if factorization == "auto":
        factorization = os.environ.get(FACTORIZATION_ENV) or "auto"
    if factorization not in FACTORIZATIONS:
        raise SpecdescError(f"unknown factorization {factorization!r}; choose one of {', '.join(FACTORIZATIONS)}"
                            + (f" (from ${FACTORIZATION_ENV})" if os.environ.get(FACTORIZATION_ENV) else ""))
    if opts.method not in METHODS:
        raise SpecdescError(f"unknown eigensolver method {opts.method!r}; choose one of {', '.join(METHODS)}")
    n, k = prob.n, prob.k

    with _thread_limit(opts.threads):
        if dense_wins(n, k):
            evals, evecs = _dense(prob)
            info.method = "dense"
        elif k > n - 2:
            raise SpecdescError(f"asked for {k} eigenvalues of a problem of size {n}; the sparse solver gives at most {n - 2}")
        else:
            method = _resolve_method(prob.B, opts.method)
            sigma = float(default_sigma(prob.A, prob.B) if opts.sigma is None else opts.sigma)
            margin = default_margin(k, method) if opts.margin is None else int(opts.margin)
            opts = replace(opts, factorization=factorization, method=method, sigma=sigma)
            for attempt in range(opts.max_retries + 1):
                m = min(k + margin, n - 1)
                info.margin, info.retries = m - k, attempt
                block = BLOCK * 2**attempt
                evals, evecs = _shift_invert(prob, opts, m, block, info)
                if not opts.check or m == k:
                    break
                if inertia_consistent(prob.A, prob.B, evals, k, info):
                    break
                log.warning("inertia check: eigenvalues missing below the computed ones; retrying with margin %d%s",
                            2 * margin, f" and blocks of {2 * block}" if method == "block" else "")
                margin *= 2
            else:
                raise SpecdescError(
                    f"the eigensolver kept missing eigenvalues after {opts.max_retries} retries (margin {margin})"
                )
            evals, evecs = evals[:k], (evecs[:, : prob.n_vec] if prob.n_vec else None)
    n_zero = prob.n_zero
    evals = np.array(evals, dtype=np.float64)
    evals[:n_zero] = 0.0
    neg = evals[n_zero:] < 0
    if neg.any():
        worst = float(evals[n_zero:][neg].min())
        scale = float(abs(evals[-1])) or 1.0
        if worst < -1e-8 * scale:
            raise SpecdescError(
                f"eigenvalue {worst:.3g} is negative beyond round-off: the operator is not positive "
                f"semidefinite or has more zero modes than the {n_zero} connected components"
            )
        evals[n_zero:][neg] = 0.0
    return evals, evecs


def dense_wins(n: int, k: int) -> bool:
    """Whether LAPACK solves an ``n``-vertex problem for ``k`` eigenvalues faster than the sparse
    path (or the sparse path cannot: ``k > n - 2``)."""
    return n <= DENSE_MIN or k > n - 2 or (n <= DENSE_MAX and n <= DENSE_PER_EIGENVALUE * k)


def dense_eigenvalues(M: np.ndarray, k: int, *, largest: bool = False) -> np.ndarray:
    """The ``k`` smallest (ascending) or largest (descending) eigenvalues of a dense symmetric
    matrix, by LAPACK: the dense path, for problems that are small and full by nature (the
    landmark MDS of Isomap)."""
    M = np.asarray(M, dtype=np.float64)
    n = M.shape[0]
    if M.ndim != 2 or M.shape != (n, n):
        raise SpecdescError(f"a dense eigenproblem needs a square matrix, got shape {M.shape}")
    if not 1 <= k <= n:
        raise SpecdescError(f"asked for {k} eigenvalues of a {n} x {n} matrix")
    with _thread_limit(1):
        if largest:
            return sla.eigh(M, eigvals_only=True, subset_by_index=[n - k, n - 1])[::-1].copy()
        return sla.eigh(M, eigvals_only=True, subset_by_index=[0, k - 1])


def _dense(prob: Problem):
    A, B, k, n_vec = prob.A, prob.B, prob.k, prob.n_vec
    a = A.toarray()
    d = B.diagonal()
    if B.count_nonzero() == np.count_nonzero(d) and (d > 0).all():
        # a diagonal B (lumped mass, graph degrees): the standard problem of B^-1/2 A B^-1/2, whose
        # eigenvectors times B^-1/2 are B-orthonormal; LAPACK solves it 1.4-1.7x faster than the
        # generalized one (synthetic tubes, 420-1,270 vertices; the same eigenvalues to 4e-13)
        s = 1.0 / np.sqrt(d)
        a *= s[:, None]
        a *= s[None, :]
        if n_vec:
            w, u = sla.eigh(a, subset_by_index=[0, k - 1])
            return w, (u * s[:, None])[:, :n_vec]
        return sla.eigh(a, eigvals_only=True, subset_by_index=[0, k - 1]), None
    b = B.toarray()
    if n_vec:
        w, v = sla.eigh(a, b, subset_by_index=[0, k - 1])
        return w, v[:, :n_vec]
    return sla.eigh(a, b, eigvals_only=True, subset_by_index=[0, k - 1]), None


def _start_vector(n: int) -> np.ndarray:
    return np.random.default_rng(20260101).uniform(0.5, 1.5, n)


def _resolve_method(B, method: str) -> str:
    """``block`` or ``arpack``: ``auto`` takes the block Lanczos exactly when ``B`` is diagonal."""
    diagonal = (B - sp.diags(B.diagonal())).count_nonzero() == 0
    if method == "block" and not diagonal:
        raise SpecdescError("method='block' needs a diagonal (lumped) mass matrix B; use method='arpack'")
    if method == "auto":
        return "block" if diagonal else "arpack"
    return method


def default_sigma(A, B) -> float:
    """The shift ``-SIGMA_REL * mean(diag A / diag B)``: just below zero at the matrices' scale."""
    ratio = A.diagonal() / B.diagonal()
    scale = float(np.mean(ratio[np.isfinite(ratio)])) if np.isfinite(ratio).any() else 1.0
    return -SIGMA_REL * (scale if scale > 0 else 1.0)


def _shift_invert(prob: Problem, opts: SolverOptions, m: int, block: int, info: SolveInfo):
    """``m`` eigenpairs by shift-invert about ``opts.sigma`` (resolved, as are ``opts.method`` and
    ``opts.factorization``), in blocks of ``block`` for the block Lanczos."""
    A, B = prob.A, prob.B
    info.sigma = sigma = opts.sigma
    if opts.method == "block":
        # factor the symmetrically scaled D^-1/2 (A - sigma B) D^-1/2 (D = B): its inverse is the
        # operator S itself, so a solve needs no scaling
        dv = 1.0 / np.sqrt(B.diagonal())
        dinv = sp.diags(dv)
        solve, info.factorization = factorize((dinv @ (A - sigma * B) @ dinv).tocsc(), opts.factorization,
                                              coords=prob.coords, info=info)
        if info.factorization == "supernodal":
            block = int(round(block * SUPERNODAL_BLOCK))
        out = _block(prob, opts, m, block, solve, info)
        if out is not None:
            return out
        # ARPACK takes over, with its own (wider) margin, through the same factor
        m = min(max(m, prob.k + default_margin(prob.k, "arpack")), prob.n - 1)
        info.margin = m - prob.k
        info.fallback = True
        log.info("block Lanczos did not converge after %d solves; falling back to ARPACK", info.n_solves)
        s_solve = solve

        def solve(x):
            scale = dv if np.ndim(x) == 1 else dv[:, None]
            return scale * s_solve(scale * x)
    else:
        solve, info.factorization = factorize((A - sigma * B).tocsc(), opts.factorization, coords=prob.coords,
                                              info=info)
    return _arpack(prob, opts, m, solve, info)


def _null_components(A, max_components: int = 64) -> np.ndarray | None:
    """Indicator vectors (n, c) of the connected components if each is an exact null vector of A.

    None when one is not (A is not a Laplacian) or when there are more than ``max_components``
    components (locking is for the few pieces of a mesh, not for a diagonal matrix).
    """
    c, labels = connected_components(A, directed=False)
    if c > max_components:
        return None
    Z = np.zeros((A.shape[0], c))
    Z[np.arange(A.shape[0]), labels] = 1.0
    scale = float(np.abs(A.diagonal()).max()) or 1.0
    if np.abs(A @ Z).max() > 1e-10 * scale:
        return None
    return Z


def _block(prob: Problem, opts: SolverOptions, m: int, block: int, solve, info: SolveInfo):
    """Block Lanczos on S = B^1/2 (A - sigma B)^-1 B^1/2, the null space locked when it is known.

    ``solve`` applies S: it is the factor of ``B^-1/2 (A - sigma B) B^-1/2``.
    """
    A, B, n, vectors, tol = prob.A, prob.B, prob.n, prob.n_vec, opts.tol
    d = np.sqrt(B.diagonal())
    Z = _null_components(A)
    c = 0 if Z is None else Z.shape[1]
    dcol = d[:, None]
    locked = None
    if Z is not None:
        locked = Z * dcol
        locked /= np.linalg.norm(locked, axis=0)
    info.method, info.block, info.locked = "block-lanczos", block, c
    if c >= m:  # everything asked for is a zero mode
        return np.zeros(m), (locked[:, :m] / dcol if vectors else None)

    def op(X):
        info.n_solves += X.shape[1]
        return solve(X)

    # the Ritz vectors that will be returned: the leading ``vectors``, after the locked ones
    n_ritz = max(0, int(vectors) - c)
    # eigenvalue tolerance for all pairs, the tighter eigenvector one for those
    tols = np.full(m - c, tol or BLOCK_TOL)
    tols[:n_ritz] = tol or BLOCK_TOL_VECTORS
    run = LanczosInfo()
    settings = LanczosSettings(block=block, tol=tols, reorth=BLOCK_REORTH)
    theta, X = block_lanczos(op, n, m - c, settings, locked=locked, vectors=n_ritz, info=run, op_owned=True)
    if not run.converged:
        return None
    lam = opts.sigma + 1.0 / theta
    order = np.argsort(lam, kind="stable")
    w = np.concatenate([np.zeros(c), lam[order]])
    if not vectors:
        return w, None
    if not np.array_equal(order[:n_ritz], np.arange(n_ritz)):
        return None  # theta <= 0 somewhere (S not positive definite): ARPACK, which will say so
    parts = ([locked / dcol] if c else []) + ([X / dcol] if n_ritz else [])
    return w, (parts[0] if len(parts) == 1 else np.hstack(parts))


def _arpack(prob: Problem, opts: SolverOptions, m: int, solve, info: SolveInfo):
    A, B, n, vectors = prob.A, prob.B, prob.n, prob.n_vec

    def matvec(x):
        info.n_solves += 1
        return solve(x)

    op = LinearOperator((n, n), matvec=matvec, matmat=solve, dtype=np.float64)
    try:
        res = eigsh(A, k=m, M=B, sigma=opts.sigma, which="LM", OPinv=op, v0=_start_vector(n), tol=opts.tol,
                    return_eigenvectors=bool(vectors))
    except Exception as exc:  # ARPACK non-convergence and friends
        raise SpecdescError(f"the eigensolver failed: {type(exc).__name__}: {exc}") from None
    info.method, info.block, info.locked = "arpack", 1, 0
    if vectors:
        w, v = res
        order = np.argsort(w)
        return w[order], v[:, order]
    return np.sort(res), None


class _thread_limit:
    def __init__(self, threads):
        self.threads = threads
        self._ctx = None

    def __enter__(self):
        if self.threads is not None:
            from threadpoolctl import threadpool_limits

            self._ctx = threadpool_limits(limits=self.threads)
            self._ctx.__enter__()
        return self

    def __exit__(self, *exc):
        if self._ctx is not None:
            self._ctx.__exit__(*exc)
        return False
