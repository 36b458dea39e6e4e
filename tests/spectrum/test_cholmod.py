"""The ctypes binding to CHOLMOD's supernodal factorization (specdesc.spectrum.cholmod)."""

import numpy as np
import pytest
import scipy.sparse as sp

from specdesc.errors import SpecdescError
from specdesc.mesh.shapes import blob
from specdesc.operators import get_operator
from specdesc.spectrum import cholmod
from specdesc.spectrum.factorize import factorize

pytest.importorskip("cvxopt")


def _shifted(m=None):
    A, B = get_operator("cotangent")(m or blob(4, seed=3))
    return sp.csc_matrix(A + 1e-3 * B)


@pytest.mark.parametrize("kind", ["simplicial", "supernodal"])
def test_block_solves_agree_with_a_dense_solve(kind):
    M = _shifted()
    n = M.shape[0]
    F = cholmod.Cholesky(M, kind)
    assert F.n == n and F.method == kind and F.ordering == "amd" and F.nnz >= M.nnz // 2 and F.flops > 0
    assert (F.supernodes > 1) == (kind == "supernodal")
    assert F.library == {"simplicial": "cholespy", "supernodal": "cvxopt"}[kind]
    rng = np.random.default_rng(0)
    B = rng.standard_normal((n, 7))
    ref = np.linalg.solve(M.toarray(), B)
    X = F.solve(B)
    assert X.shape == (n, 7) and X.flags.f_contiguous
    np.testing.assert_allclose(X, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
    # one column, a C-ordered block and a block of another width reuse the same workspace
    np.testing.assert_allclose(F.solve(B[:, 3]), ref[:, 3], rtol=1e-9, atol=1e-12 * np.abs(ref).max())
    np.testing.assert_allclose(F(np.ascontiguousarray(B[:, :2])), ref[:, :2], rtol=1e-9,
                               atol=1e-12 * np.abs(ref).max())
    assert np.array_equal(F.solve(B), X)  # repeatable


def test_a_given_ordering_gives_the_same_solution():
    M = _shifted()
    n = M.shape[0]
    b = np.random.default_rng(1).standard_normal(n)
    perm = np.random.default_rng(2).permutation(n)
    F = cholmod.SupernodalCholesky(M, perm=perm)
    assert F.ordering == "given"
    np.testing.assert_allclose(F.solve(b), cholmod.SupernodalCholesky(M).solve(b), rtol=1e-9)
    with pytest.raises(SpecdescError, match="entries"):
        cholmod.SupernodalCholesky(M, perm=perm[:-1])


def test_only_the_lower_triangle_is_read():
    M = _shifted()
    garbage = sp.triu(sp.random(*M.shape, density=0.01, random_state=0), k=1)
    b = np.ones(M.shape[0])
    np.testing.assert_allclose(cholmod.SupernodalCholesky(M + garbage).solve(b),
                               cholmod.SupernodalCholesky(M).solve(b), rtol=1e-12)


def test_an_indefinite_matrix_is_refused_with_the_column():
    A, B = get_operator("cotangent")(blob(4, seed=3))
    for kind in ("simplicial", "supernodal"):
        with pytest.raises(SpecdescError, match=r"not positive definite \(CHOLMOD stopped at column \d+"):
            cholmod.Cholesky(sp.csc_matrix(A - 5.0 * B), kind)


def test_a_library_of_another_layout_is_refused_and_auto_goes_on(monkeypatch, caplog):
    """The declared structures are checked against what cholmod_l_start writes: a library whose defaults
    sit elsewhere is refused with the reason, and auto takes the next factorization."""
    for load in (cholmod.supernodal_library, cholmod.simplicial_library):
        load.cache_clear()
    monkeypatch.setitem(cholmod._DEFAULTS, "grow2", 6)  # as if the field held another value
    try:
        for load in (cholmod.supernodal_library, cholmod.simplicial_library):
            with pytest.raises(SpecdescError, match="grow2=5, expected 6"):
                load()
        assert cholmod.version() is None
        M = _shifted()
        solve, used = factorize(M)
        assert used not in ("supernodal", "simplicial")
        assert "CHOLMOD through its C interface unavailable" in caplog.text
        b = np.ones(M.shape[0])
        np.testing.assert_allclose(M @ solve(b), b, rtol=1e-8)
    finally:
        monkeypatch.undo()
        for load in (cholmod.supernodal_library, cholmod.simplicial_library):
            load.cache_clear()
    assert cholmod.version()[0] in cholmod.VERSIONS and cholmod.simplicial_library().wheel == "cholespy"


def test_a_factor_frees_what_it_holds():
    """A collected factor frees its factor and solve workspace: CHOLMOD's Common counts the objects it
    allocated and not yet freed (malloc_count), and its bytes in use."""
    import gc

    M = _shifted(blob(3, seed=4))
    for kind in ("simplicial", "supernodal"):
        F = cholmod.Cholesky(M, kind)
        F.solve(np.ones((M.shape[0], 3)))
        common = F._common
        assert common.malloc_count > 0 and common.memory_inuse > 8 * F.nnz
        del F
        gc.collect()
        assert common.malloc_count == 0 and common.memory_inuse == 0
