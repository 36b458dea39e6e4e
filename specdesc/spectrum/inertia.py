"""Sylvester's law of inertia: how many eigenvalues of ``A x = lambda B x`` lie below a shift, counted
from the signs of an ``LDL^T`` factorization, to check that a solve missed none."""

from __future__ import annotations

import logging

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from ..errors import SpecdescError

log = logging.getLogger(__name__)

#: below this size the count uses LAPACK's dense Bunch-Kaufman factorization
DENSE_COUNT_MAX = 1200


def count_below(A, B, tau: float) -> int:
    """Number of eigenvalues of ``A x = lambda B x`` below ``tau`` (Sylvester's law of inertia).

    Counts the negative pivots of an ``LDL^T`` factorization of ``A - tau B``: SuperLU with a
    symmetric fill-reducing permutation and diagonal pivots only (so ``U = D L^T``), or LAPACK's
    Bunch-Kaufman ``ldl`` for small matrices. ``tau`` should lie in a spectral gap.

    Parameters
    ----------
    A : (n, n) sparse matrix or array
        Symmetric (the stiffness).
    B : (n, n) sparse matrix or array
        Symmetric positive definite (the mass).
    tau : float
        The shift. At an eigenvalue (or within round-off of one) the count is not reliable.

    Returns
    -------
    int
        How many eigenvalues, with multiplicity, are below ``tau``.

    Raises
    ------
    SpecdescError
        SuperLU (for ``n >`` :data:`DENSE_COUNT_MAX`) pivoted off the diagonal, so the count cannot be read.

    References
    ----------
    .. [1] J. J. Sylvester, "A demonstration of the theorem that every homogeneous quadratic polynomial
       is reducible by real orthogonal substitutions to the form of a sum of positive and negative
       squares", Philosophical Magazine 4(23), 138-142, 1852.
    .. [2] J. R. Bunch, L. Kaufman, "Some stable methods for calculating inertia and solving symmetric
       linear systems", Mathematics of Computation 31(137), 163-179, 1977.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> from specdesc.operators import get_operator
    >>> A, B = get_operator("cotangent").assemble(icosphere(1), {"mass": "voronoi"})
    >>> count_below(A, B, 1.0), count_below(A, B, 3.0)  # eigenvalues 0, 2 (three times), 5.488, ...
    (1, 4)
    """
    M = (sp.csc_matrix(A) - tau * sp.csc_matrix(B)).tocsc()
    n = M.shape[0]
    if n <= DENSE_COUNT_MAX:
        _, d, _ = sla.ldl(M.toarray())
        return int(np.sum(np.linalg.eigvalsh(d) < 0))  # d is block diagonal (1x1 and 2x2)
    lu = splu(M, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    if not np.array_equal(lu.perm_r, lu.perm_c):
        raise SpecdescError("inertia count failed: SuperLU pivoted off the diagonal")
    return int(np.sum(lu.U.diagonal() < 0))


def inertia_consistent(A, B, evals, k, info) -> bool:
    """Check that exactly ``j`` eigenvalues lie below a gap at index ``j >= k`` of ``evals``."""
    ev = np.asarray(evals)
    m = len(ev)
    if m <= k:
        return True
    lo = ev[k - 1 : m - 1]
    hi = ev[k:m]
    rel = (hi - lo) / np.maximum(np.abs(hi), 1e-300)
    j = k + int(np.argmax(rel))  # cut at the widest relative gap after the k-th value
    tau = 0.5 * (ev[j - 1] + ev[j])
    below = count_below(A, B, tau)
    info.inertia_checked = True
    if below != j:
        log.info("inertia: %d eigenvalues below %.6g, solver found %d", below, tau, j)
    return below == j
