"""Thick-restarted block Lanczos for the largest eigenpairs of a symmetric operator.

This is the workhorse behind :func:`specdesc.spectrum.backend.eigensolve` for lumped (diagonal)
mass matrices. ARPACK extends its Krylov basis one vector at a time and reorthogonalizes each new
vector with matrix-vector products against the whole basis, so at 40k+ vertices two thirds of its
time goes to memory-bound level-2 BLAS rather than to the factorization's triangular solves. Here
the basis grows by a block of ``b`` columns per step:

* the operator is applied to ``b`` columns at once (one multi-right-hand-side triangular solve is
  2-3x cheaper per column than ``b`` single ones);
* each new block is orthogonalized against the basis by block classical Gram-Schmidt
  (matrix-matrix products), with a second pass where the first one cancelled more than
  ``reorth``-fold ("twice is enough") or where the basis is losing orthogonality (below), and
  normalized by Cholesky QR;
* the projected matrix ``H = V^T S V`` is assembled from the orthogonalization coefficients, its
  eigenpairs are the Ritz pairs, and the residual norm of Ritz pair ``i`` is
  ``|R Y[last block, i]|`` (the block Krylov relation ``S V = V H + P R E^T``);
* ``H``'s eigenproblem is solved only at convergence checks, spaced by the residuals' observed rate
  (:func:`_check_gap`), and at restarts;
* when the basis reaches ``max_basis`` columns it is restarted thickly on the leading Ritz vectors.

Known invariant vectors (the exact null space of a Laplacian, one per connected component) are
locked: the basis is kept orthogonal to them and they never enter ``H``.

Loss of orthogonality. In exact arithmetic ``S P_j`` couples only to the blocks ``P_j`` and
``P_{j-1}`` (and, on the first step after a restart, to the kept Ritz vectors), so first-pass
coefficients outside that band measure how far the basis has drifted from orthogonal. Once Ritz
pairs converge, one Gram-Schmidt pass lets that drift grow geometrically (about tenfold a step
on a 2,562-vertex blob whose leading pairs converged to 1e-12 early: orthogonality 2e-7, no pair
converging at the 1e-9 asked for, 2,800 operator columns, then ARPACK). A second pass whenever an
out-of-band coefficient exceeds :data:`BAND_TOL` times the block's norm keeps the basis orthogonal
to 1e-12 there (convergence in 272 columns), and costs 0-4 extra passes of about 30 steps on
TOSCA meshes and icospheres (measured: cat0, michael0, wolf0, 10k-41k spheres).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np
from scipy.linalg import blas

#: second Gram-Schmidt pass when a coefficient outside Lanczos's band exceeds this times the block norm
BAND_TOL = 1e-10
#: at most this many block steps between two convergence checks (1: a check at every step)
MAX_CHECK_GAP = 8
#: rows per chunk when a C-ordered block is copied into Fortran order
_COPY_ROWS = 4096


@dataclass
class LanczosInfo:
    """What one run did: operator applications (columns), block steps, restarts, convergence checks
    (projected eigenproblems solved), basis size.

    ``projected`` sums the basis width each block was projected against (the Gram-Schmidt work,
    in columns of length n, per column of the block).
    """

    columns: int = 0
    projected: int = 0
    steps: int = 0
    restarts: int = 0
    reorth: int = 0
    checks: int = 0
    basis: int = 0
    converged: bool = False


def _coefficients(V: np.ndarray, W: np.ndarray) -> np.ndarray:
    """``V^T W`` for a Fortran-ordered ``V`` (n, j) and ``W`` (n, b): one GEMM, no copies.

    numpy's ``V.T @ W`` on the same arrays took 1.7x as long (52k x 150 times 52k x 8, single-threaded
    OpenBLAS, C-ordered ``W``): the Gram-Schmidt products are memory-bound and the layout decides.
    """
    return blas.dgemm(1.0, V, W, trans_a=True)


def _subtract(W: np.ndarray, V: np.ndarray, C: np.ndarray) -> None:
    """``W -= V C`` in place (``W`` Fortran-ordered): one GEMM with ``beta = 1``, no temporary.

    numpy's ``W -= V @ C`` writes ``V C`` to a temporary first and took 2.1x as long.
    """
    out = blas.dgemm(-1.0, V, C, beta=1.0, c=W, overwrite_c=True)
    if out is not W:  # BLAS could not write into W (not Fortran-ordered): keep the result anyway
        W[...] = out


def _fortran_copy(X, owned: bool = False) -> np.ndarray:
    """A Fortran-ordered float copy of ``X`` (n, b), made a few thousand rows at a time; ``X`` itself
    when it is ``owned`` (the caller may overwrite it) and already a Fortran-ordered float array.

    A C-ordered block copied whole into Fortran order took 2.7x as long (52k x 8: 1.05 ms against
    0.39) as copied in row chunks, whose transposition stays in cache. CHOLMOD's solves return fresh
    Fortran-ordered blocks: copying those again took 1.2 s of a 22 s run at 655k vertices.
    """
    if owned and isinstance(X, np.ndarray) and X.dtype == np.float64 and X.ndim == 2 and X.flags.f_contiguous \
            and X.flags.writeable:
        return X
    X = np.asarray(X, dtype=float)
    out = np.empty(X.shape, order="F")
    for s in range(0, X.shape[0], _COPY_ROWS):
        out[s : s + _COPY_ROWS] = X[s : s + _COPY_ROWS]
    return out


def _restart_in_place(V: np.ndarray, c: int, j: int, Y: np.ndarray) -> None:
    """``V[:, c : c + keep] = V[:, c : c + j] @ Y`` (``Y`` is (j, keep)), a few thousand rows at a time.

    Each row block of the product reads only the same rows of ``V``, so it can overwrite them: no
    (n, keep) temporary, which was the run's peak memory at 655k vertices (54 columns, 283 MB of a
    2.1 GB peak).
    """
    Y = np.asfortranarray(Y)
    keep = Y.shape[1]
    for s in range(0, V.shape[0], _COPY_ROWS):
        rows = slice(s, s + _COPY_ROWS)
        V[rows, c : c + keep] = V[rows, c : c + j] @ Y


def _column_norms(W: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("ij,ij->j", W, W))


def _project_out(X: np.ndarray, V: np.ndarray) -> np.ndarray:
    """``X`` minus its components along the orthonormal columns of ``V`` (two passes)."""
    if V.shape[1]:
        X = X - V @ (V.T @ X)
        X = X - V @ (V.T @ X)
    return X


def _orthonormal_block(W: np.ndarray, V: np.ndarray, rng) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal ``P`` and ``R`` with ``W = P R`` (to rounding), ``P`` orthogonal to ``V``.

    ``W`` must already be orthogonal to the orthonormal columns of ``V``. Cholesky QR twice when ``W`` is well
    conditioned; otherwise Householder QR, and columns that ``W`` does not span (an invariant
    subspace was found) are replaced by random directions orthogonal to everything, with ``R``
    computed as ``P^T W`` so that the Krylov relation stays exact.
    """
    try:
        L1 = np.linalg.cholesky(W.T @ W)
        d = np.abs(np.diag(L1))
        if d.min() > 1e-6 * d.max():
            # Q = W L1^-T and then Q L2^-T as triangular solves from the right (BLAS dtrsm, Fortran-ordered
            # like W and V; half the time of forming the inverses and multiplying); W itself is kept
            Q = blas.dtrsm(1.0, L1, W, side=1, lower=1, trans_a=1)
            L2 = np.linalg.cholesky(Q.T @ Q)
            Q = blas.dtrsm(1.0, L2, Q, side=1, lower=1, trans_a=1, overwrite_b=1)
            return Q, L2.T @ L1.T
    except np.linalg.LinAlgError:
        pass
    Q, R = np.linalg.qr(W)
    d = np.abs(np.diag(R))
    bad = d <= 1e-10 * max(float(d.max()), np.finfo(float).tiny)
    if bad.any():
        Q = np.hstack([Q[:, ~bad], rng.standard_normal((W.shape[0], int(bad.sum())))])
    Q = _project_out(Q, V)
    Q, _ = np.linalg.qr(Q)
    return Q, Q.T @ W


def _check_gap(last: tuple[int, float] | None, step: int, worst: float) -> int:
    """Steps until the next convergence check: half of those the residuals' last rate predicts.

    ``worst`` is the largest ratio of residual to tolerance over the wanted pairs (converged at 1).
    The projected eigenproblem costs as much as a few Gram-Schmidt passes once the basis holds a few
    hundred columns, and far from convergence its answer is not used: checking at half the predicted
    distance (at most :data:`MAX_CHECK_GAP` steps) skips most checks, and Lanczos's convergence, which
    speeds up rather than slows down, would have to more than double its rate to be overshot.
    """
    if last is None or not worst < last[1] or step <= last[0]:
        return 1  # no rate yet, or no progress: check at the next step
    rate = (worst / last[1]) ** (1.0 / (step - last[0]))  # per step, < 1
    to_go = np.log(worst) / -np.log(rate)
    return int(min(MAX_CHECK_GAP, max(1, to_go // 2)))


@dataclass(frozen=True)
class LanczosSettings:
    """How :func:`block_lanczos` iterates: one value, made once.

    Attributes
    ----------
    block : int, default 8
        Block size ``b``: columns added to the basis per step.
    tol : float or (m,) array, default 1e-8
        Ritz pair ``i`` is converged when its residual norm is at most ``tol[i] * theta[i]``.
        Eigenvalue errors are of the order of the squared residual over the gap, far below
        ``tol``; eigenvector errors of the order of the residual over the gap.
    max_basis : int, optional
        Basis size that triggers a thick restart; default ``max(3 m, m + 6 b)``.
    max_columns : int, optional
        Give up (``info.converged = False``) after this many operator columns; default
        ``max(40 m, 2000)``.
    reorth : float, default sqrt(2)
        Second Gram-Schmidt pass for a block when the first pass shrank one of its columns by
        more than this factor. ``sqrt(2)`` is the classical criterion (Daniel, Gragg, Kaufman and
        Stewart); a larger factor trades orthogonality (about ``eps * reorth``) for speed.
    seed : int
        Seed of the random first block.
    """

    block: int = 8
    tol: float | np.ndarray = 1e-8
    max_basis: int | None = None
    max_columns: int | None = None
    reorth: float = 2.0**0.5
    seed: int = 20260101

    def with_(self, **overrides) -> "LanczosSettings":
        """These settings with some fields replaced; an unknown name is an error listing the fields."""
        known = {f.name for f in fields(self)}
        bad = sorted(set(overrides) - known)
        if bad:
            raise TypeError(f"unknown Lanczos setting {', '.join(bad)}; the settings: {', '.join(sorted(known))}")
        return replace(self, **overrides) if overrides else self


def block_lanczos(
    op,
    n: int,
    m: int,
    settings: LanczosSettings | None = None,
    *,
    locked: np.ndarray | None = None,
    vectors: bool | int = True,
    start: np.ndarray | None = None,
    info: LanczosInfo | None = None,
    op_owned: bool = False,
    **overrides,
):
    """The ``m`` largest eigenpairs of a symmetric positive semidefinite operator.

    Parameters
    ----------
    op : callable
        ``op(X)`` returns ``S @ X`` for an ``(n, b)`` array ``X``.
    n, m : int
        Problem size; number of eigenpairs wanted (besides the locked ones).
    settings : LanczosSettings, optional
        Block size, tolerance, restart size, budget, reorthogonalization, seed.
    locked : (n, c) orthonormal array, optional
        Exact invariant vectors to keep the basis orthogonal to; they are not returned.
    vectors : bool or int, default True
        Which Ritz vectors to form (an ``n x basis x count`` product): all ``m`` (True), none (False;
        ``X`` is None), or an int: that many leading ones, those of the largest Ritz values.
    start : (n, b) array, optional
        The first block instead of a random one (a warm start: vectors near the wanted invariant
        subspace, such as a nearby problem's eigenvectors); its width is the block size.
    info : LanczosInfo, optional
        Filled in with what the run did.
    op_owned : bool, default False
        ``op`` returns a new array at every call, which the iteration may overwrite (a factor's
        solve does): a Fortran-ordered float64 result is then used as it is, not copied.
    **overrides
        Fields of :class:`LanczosSettings` over ``settings`` (``block=4``, ``tol=1e-10``).

    Returns
    -------
    theta : (m,) descending Ritz values
    X : (n, m) orthonormal Ritz vectors (Fortran-ordered; (n, vectors) for an int), or None
    """
    cfg = (settings or LanczosSettings()).with_(**overrides)
    block, tol, max_basis, max_columns, reorth = cfg.block, cfg.tol, cfg.max_basis, cfg.max_columns, cfg.reorth
    seed = cfg.seed
    info = info if info is not None else LanczosInfo()
    n_vec = m if isinstance(vectors, (bool, np.bool_)) and vectors else max(0, min(int(vectors), m))  # False: 0
    rng = np.random.default_rng(seed)
    c = 0 if locked is None else locked.shape[1]
    if start is not None:
        block = np.asarray(start).shape[1]
    b = int(max(1, min(block, n - c - m)))
    if m < 1 or b < 1:
        raise ValueError(f"cannot find {m} eigenpairs of a problem of size {n} with {c} locked")
    if max_basis is None:
        max_basis = max(3 * m, m + 6 * b)
    max_basis = int(min(max_basis, n - c - b))
    max_columns = max(40 * m, 2000) if max_columns is None else int(max_columns)
    keep = min(max_basis - b, m + max(b, m // 2))
    if keep < m:
        raise ValueError(f"basis of {max_basis} columns is too small for {m} eigenpairs in blocks of {b}")

    # V = [locked | Krylov basis]: the locked columns ride along in every projection (one GEMM)
    # but take no part in H, the Ritz pairs or restarts
    V = np.empty((n, c + max_basis + b), order="F")
    if c:
        V[:, :c] = locked
    H = np.zeros((max_basis + b, max_basis + b))
    first = rng.standard_normal((n, b)) if start is None else np.array(start, dtype=np.float64, order="F")[:, :b]
    P, _ = _orthonormal_block(_project_out(first, V[:, :c]), V[:, :c], rng)
    j = 0  # Krylov columns
    band = 0  # Krylov columns [0, band) that the next block may not couple to in exact arithmetic
    check_at, last = 0, None  # the step of the next convergence check; (step, worst ratio) at the last one
    while True:
        w = P.shape[1]
        V[:, c + j : c + j + w] = P
        j += w
        W = _fortran_copy(op(P), op_owned)  # an array of our own, which is overwritten
        info.columns += w
        info.steps += 1
        Vj = V[:, : c + j]  # a Fortran-ordered view
        info.projected += c + j
        C = _coefficients(Vj, W)
        norm0 = _column_norms(W)
        _subtract(W, Vj, C)
        # a second pass only where the first cancelled a lot (the loss of orthogonality after one
        # classical Gram-Schmidt pass is about eps * |W| / |W - V C|), or where coefficients outside
        # the band show that the basis has drifted
        drift = band > 0 and float(np.abs(C[c : c + band]).max()) > BAND_TOL * float(norm0.max())
        if drift or np.any(norm0 > reorth * _column_norms(W)):
            C2 = _coefficients(Vj, W)
            _subtract(W, Vj, C2)
            C += C2
            info.reorth += 1
        C = C[c:]
        H[:j, j - w : j] = C
        H[j - w : j, :j] = C.T
        P, R = _orthonormal_block(W, Vj, rng)
        band = j - w  # the next block couples to this one and to itself only
        if j < m:  # too few Ritz pairs yet (and a restart needs j > max_basis - b >= m)
            continue
        restart = j + P.shape[1] > max_basis
        if info.steps < check_at and not restart and info.columns < max_columns:
            continue  # far from converged: the Ritz pairs are not needed at this step
        theta, Y = np.linalg.eigh(H[:j, :j])
        theta, Y = theta[::-1], Y[:, ::-1]
        info.checks += 1
        Kj = V[:, c : c + j]
        res = np.linalg.norm(R @ Y[j - w : j, :m], axis=0)
        bound = tol * np.abs(theta[:m])  # tol broadcasts: scalar or (m,)
        done = bool(np.all(res <= bound))
        if done or info.columns >= max_columns:
            info.converged, info.basis = done, j
            return theta[:m], (blas.dgemm(1.0, Kj, Y[:, :n_vec]) if n_vec else None)
        worst = float(np.max(res / np.maximum(bound, np.finfo(float).tiny)))
        check_at = info.steps + _check_gap(last, info.steps, worst)
        last = (info.steps, worst)
        if restart:
            # thick restart on the leading Ritz vectors: S (V Y_k) = (V Y_k) Theta_k + P R Y_last,k,
            # so H becomes diagonal and its coupling to P is picked up when S P is projected
            info.restarts += 1
            _restart_in_place(V, c, j, Y[:, :keep])
            H[:] = 0.0
            H[np.arange(keep), np.arange(keep)] = theta[:keep]
            j = keep
            band = 0  # the first block after a restart couples to every kept Ritz vector
