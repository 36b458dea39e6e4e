"""The eigen-backend against analytic spectra, a dense solver and Sylvester's law of inertia."""

import numpy as np
import pytest
import scipy.linalg as sla

from specdesc.errors import SpecdescError
from specdesc.mesh.shapes import blob, icosphere
from specdesc.operators import get_operator
from specdesc.spectrum import backend
from specdesc.spectrum.backend import SolveInfo, count_below, eigensolve


def sphere_spectrum(n):
    """l(l+1) with multiplicity 2l+1: the unit sphere's Laplace-Beltrami eigenvalues."""
    return np.concatenate([[l * (l + 1)] * (2 * l + 1) for l in range(20)])[:n]


# Tolerance per level: the cotangent eigenvalues converge as h^2, i.e. 4x per subdivision level.
# The maximum relative error of l = 1..4 was measured as 1.7 * 4**-level (level 3: 2.6e-2,
# 4: 6.6e-3, 5: 1.6e-3); the bound allows 2.5 * 4**-level (3: 3.9e-2, 4: 9.8e-3, 5: 2.4e-3).
@pytest.mark.parametrize("level", [3, 4, 5])
def test_cotangent_sphere_converges_to_l_l_plus_1(level):
    rtol = 2.5 * 4.0**-level
    A, B = get_operator("cotangent")(icosphere(level))
    w, _ = eigensolve(A, B, 25, n_zero=1)
    exact = sphere_spectrum(25)
    assert w[0] == 0.0
    err = np.abs(w[1:] - exact[1:]) / exact[1:]
    assert err.max() < rtol


def test_sphere_errors_shrink_with_refinement():
    errs = []
    for level in (3, 4, 5):
        A, B = get_operator("cotangent")(icosphere(level))
        w, _ = eigensolve(A, B, 16, n_zero=1)
        errs.append(np.abs(w[1:] - sphere_spectrum(16)[1:]).max())
    assert errs[0] > 3 * errs[1] > 9 * errs[2]  # second order: about 4x per level


def test_no_copy_missing_at_41k_vertices():
    """k = 36 holds l = 0..5 completely: multiplicities 1, 3, 5, 7, 9, 11."""
    A, B = get_operator("cotangent")(icosphere(6))
    info = SolveInfo()
    w, _ = eigensolve(A, B, 36, n_zero=1, check=True, info=info)
    assert info.method == "shift-invert" and info.inertia_checked
    groups = np.round(w).astype(int)
    counts = [int(np.sum(groups == l * (l + 1))) for l in range(6)]
    assert counts == [1, 3, 5, 7, 9, 11]
    np.testing.assert_allclose(w[1:], sphere_spectrum(36)[1:], rtol=1e-3)
    # and the inertia count agrees: exactly 36 eigenvalues below the gap between l = 5 and l = 6
    assert count_below(A, B, 36.0) == 36


def test_sparse_agrees_with_dense_under_3k(monkeypatch):
    m = blob(4, seed=5)  # 2,562 vertices
    assert m.n_verts < 3000
    for op in ("cotangent", "graph"):
        A, B = get_operator(op)(m)
        exact = sla.eigh(A.toarray(), B.toarray(), eigvals_only=True, subset_by_index=[0, 39])
        info = SolveInfo()
        w, v = eigensolve(A, B, 40, n_zero=1, vectors=True, info=info)
        assert info.method == "shift-invert"
        np.testing.assert_allclose(w[1:], exact[1:], rtol=1e-9)
        # B-orthonormal eigenvectors satisfying A v = lambda B v
        np.testing.assert_allclose(v.T @ (B @ v), np.eye(40), atol=1e-8)
        res = A @ v - (B @ v) * w
        assert np.abs(res).max() < 1e-6 * np.abs(A @ v).max()


def test_dense_path_small_meshes():
    A, B = get_operator("cotangent")(icosphere(2))
    info = SolveInfo()
    w, _ = eigensolve(A, B, 10, info=info)
    assert info.method == "dense"
    exact = sla.eigh(A.toarray(), B.toarray(), eigvals_only=True)[:10]
    np.testing.assert_allclose(w[1:], exact[1:], rtol=1e-12)
    assert w[0] == 0.0


@pytest.mark.parametrize("factorization", ["cholespy", "superlu"])
def test_factorizations_agree(factorization):
    A, B = get_operator("cotangent")(blob(4, seed=6))
    ref, _ = eigensolve(A, B, 20, factorization="superlu")
    info = SolveInfo()
    w, _ = eigensolve(A, B, 20, factorization=factorization, info=info)
    assert info.factorization == factorization
    np.testing.assert_allclose(w, ref, rtol=1e-10, atol=1e-12)


def test_repeatable():
    A, B = get_operator("graph")(blob(4, seed=7))
    w1, v1 = eigensolve(A, B, 12, vectors=True)
    w2, v2 = eigensolve(A, B, 12, vectors=True)
    assert np.array_equal(w1, w2) and np.array_equal(v1, v2)


def test_count_below_matches_dense():
    for m in (blob(3, seed=8), blob(4, seed=8)):  # dense LDL path and SuperLU path
        A, B = get_operator("cotangent")(m)
        w = sla.eigh(A.toarray(), B.toarray(), eigvals_only=True)
        for j in (1, 7, 30):
            tau = 0.5 * (w[j - 1] + w[j])
            assert count_below(A, B, tau) == j


def test_check_detects_a_missing_eigenvalue(monkeypatch):
    """Simulate ARPACK dropping a copy: the inertia check notices and the retry repairs it."""
    A, B = get_operator("cotangent")(blob(4, seed=9))
    ref, _ = eigensolve(A, B, 15)
    real = backend._shift_invert
    calls = []

    def lossy(A, B, m, vectors, sigma, factorization, tol, info):
        w, v = real(A, B, m, vectors, sigma, factorization, tol, info)
        calls.append(m)
        if len(calls) == 1:  # first attempt loses eigenvalue #5
            return np.delete(w, 5), None
        return w, v

    monkeypatch.setattr(backend, "_shift_invert", lossy)
    info = SolveInfo()
    w, _ = eigensolve(A, B, 15, check=True, info=info)
    assert len(calls) == 2 and info.retries == 1 and calls[1] > calls[0]
    np.testing.assert_allclose(w, ref, rtol=1e-10, atol=1e-12)
    calls.clear()
    # without check the loss goes unnoticed: that is what check=True is for
    w_bad, _ = eigensolve(A, B, 15)
    assert not np.allclose(w_bad, ref)


def test_zero_modes_exact_and_errors():
    A, B = get_operator("graph")(icosphere(1))
    w, _ = eigensolve(A, B, 5, n_zero=1)
    assert w[0] == 0.0 and w[1] > 0
    with pytest.raises(SpecdescError, match="at most"):
        eigensolve(A, B, A.shape[0] + 1)
    with pytest.raises(SpecdescError, match="unknown factorization"):
        eigensolve(A, B, 3, factorization="qr")
