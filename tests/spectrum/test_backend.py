"""The eigen-backend against analytic spectra, a dense solver and Sylvester's law of inertia."""

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from specdesc.errors import SpecdescError
from specdesc.mesh.shapes import blob, icosphere
from specdesc.operators import get_operator
from specdesc.spectrum import backend
from specdesc.spectrum.backend import BLOCK, SUPERNODAL_BLOCK, SolveInfo, count_below, dense_wins, eigensolve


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


@pytest.mark.parametrize("method", ["block", "arpack"])
def test_no_copy_missing_at_41k_vertices(method):
    """k = 36 holds l = 0..5 completely: multiplicities 1, 3, 5, 7, 9, 11 (block size is 8)."""
    A, B = get_operator("cotangent")(icosphere(6))
    info = SolveInfo()
    w, _ = eigensolve(A, B, 36, n_zero=1, check=True, method=method, info=info)
    assert info.method == {"block": "block-lanczos", "arpack": "arpack"}[method]
    assert info.inertia_checked and info.retries == 0
    groups = np.round(w).astype(int)
    counts = [int(np.sum(groups == l * (l + 1))) for l in range(6)]
    assert counts == [1, 3, 5, 7, 9, 11]
    np.testing.assert_allclose(w[1:], sphere_spectrum(36)[1:], rtol=1e-3)
    # and the inertia count agrees: exactly 36 eigenvalues below the gap between l = 5 and l = 6
    assert count_below(A, B, 36.0) == 36


@pytest.mark.parametrize("method", ["block", "arpack"])
def test_sparse_agrees_with_dense_under_3k(method):
    m = blob(4, seed=5)  # 2,562 vertices
    assert m.n_verts < 3000
    for op in ("cotangent", "graph"):
        A, B = get_operator(op)(m)
        exact = sla.eigh(A.toarray(), B.toarray(), eigvals_only=True, subset_by_index=[0, 39])
        info = SolveInfo()
        w, v = eigensolve(A, B, 40, n_zero=1, vectors=True, method=method, info=info)
        assert info.method == {"block": "block-lanczos", "arpack": "arpack"}[method]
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


@pytest.mark.parametrize("mass", ["diagonal", "full"])
def test_dense_path_eigenpairs_are_b_orthonormal_for_diagonal_and_full_mass(mass):
    """A diagonal B goes through the standard form B^-1/2 A B^-1/2, any other B through LAPACK's
    generalized solver: both must give the generalized problem's eigenpairs."""
    A, B = get_operator("cotangent")(icosphere(2))  # 162 vertices: dense
    if mass == "full":  # a symmetric positive definite B with off-diagonal entries
        E = sp.diags(np.ones(A.shape[0] - 1), 1)
        B = sp.csc_matrix(B + 0.1 * B.diagonal().min() * (E + E.T))
    info = SolveInfo()
    w, v = eigensolve(A, B, 12, vectors=True, info=info)
    assert info.method == "dense"
    exact = sla.eigh(A.toarray(), B.toarray(), eigvals_only=True)[:12]
    np.testing.assert_allclose(w[1:], exact[1:], rtol=1e-11)
    np.testing.assert_allclose(v.T @ (B @ v), np.eye(12), atol=1e-11)
    assert np.abs(A @ v - (B @ v) * w).max() < 1e-9 * np.abs(A @ v).max()


@pytest.mark.parametrize("factorization", ["simplicial", "supernodal", "cholespy", "superlu"])
def test_factorizations_agree(factorization):
    A, B = get_operator("cotangent")(blob(4, seed=6))
    ref, _ = eigensolve(A, B, 20, factorization="superlu")
    info = SolveInfo()
    w, _ = eigensolve(A, B, 20, factorization=factorization, info=info)
    assert info.factorization == factorization
    np.testing.assert_allclose(w, ref, rtol=1e-10, atol=1e-12)


def test_auto_is_cholmod_through_its_c_interface_and_never_loads_sksparse_minimal(monkeypatch):
    """auto takes CHOLMOD through its C interface: the simplicial factorization where it is cheap, the
    supernodal one (cvxopt's library, on OpenBLAS) where the analysis counts more flops; sksparse_minimal
    breaks cholespy (and LaPy's CHOLMOD path) in a process: auto must not import it."""
    import sys

    from specdesc.spectrum import cholmod

    A, B = get_operator("graph")(blob(4, seed=6))
    info = SolveInfo()
    w, _ = eigensolve(A, B, 20, info=info)
    assert info.factorization == "simplicial"
    monkeypatch.setattr(cholmod, "SIMPLICIAL_MAX_FLOPS", 0.0)  # as if the factorization were dear
    info = SolveInfo()
    w2, _ = eigensolve(A, B, 20, info=info)
    assert info.factorization == "supernodal"
    assert info.block == round(BLOCK * SUPERNODAL_BLOCK)  # wider blocks through a supernodal factor
    # another block size is another Lanczos run: equal to the block tolerance's bound (BLOCK_TOL)
    np.testing.assert_allclose(w2, w, rtol=1e-10, atol=1e-14)
    assert "sksparse_minimal" not in sys.modules


def test_an_indefinite_matrix_ends_with_superlu():
    """The Cholesky factorizations refuse an indefinite matrix (or give an inaccurate factor, caught by the
    residual check); auto goes on to SuperLU."""
    from specdesc.spectrum.backend import factorize

    A, B = get_operator("cotangent")(icosphere(3))
    M = sp.csc_matrix(A - 5.0 * B)  # eigenvalues on both sides of 5
    solve, used = factorize(M)
    assert used in ("cholmod", "superlu")  # scikit-sparse's LDL' where it is installed, else SuperLU
    for kind in ("supernodal", "simplicial"):
        with pytest.raises(SpecdescError, match="not positive definite"):
            factorize(M, kind)
    b = np.random.default_rng(0).standard_normal(M.shape[0])
    np.testing.assert_allclose(M @ solve(b), b, atol=1e-8 * np.abs(b).max())


_FRESH = """
import json, sys
import numpy as np
from specdesc.mesh.shapes import blob
from specdesc.operators import get_operator
from specdesc.spectrum.backend import SolveInfo, eigensolve
A, B = get_operator("cotangent")(blob(4, seed=6))
info = SolveInfo()
w, v = eigensolve(A, B, 20, vectors=True, factorization=sys.argv[1], info=info)
res = float(np.abs(A @ v - (B @ v) * w).max() / np.abs(A @ v).max())
ref, _ = eigensolve(A, B, 20, factorization="superlu")
print(json.dumps({"used": info.factorization, "w": w.tolist(), "ref": ref.tolist(), "res": res}))
try:
    eigensolve(A, B, 20, factorization=sys.argv[2])
    print(json.dumps({"error": None}))
except Exception as exc:
    print(json.dumps({"error": str(exc)}))
"""


def _fresh(first: str, then: str) -> tuple[dict, dict]:
    import json
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", _FRESH, first, then], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    a, b = (json.loads(line) for line in out.stdout.strip().splitlines()[-2:])
    return a, b


def test_sksparse_minimal_on_request_agrees_and_then_refuses_cholespy():
    """In a fresh interpreter (loading it breaks cholespy for the rest of the process): the same eigenpairs
    as SuperLU, and asking for cholespy then is a clear error, not a broken module."""
    import importlib.util

    if importlib.util.find_spec("sksparse_minimal") is None:  # not imported here: it would break cholespy
        pytest.skip("sksparse_minimal is not installed (pip install 'specdesc[sksparse_minimal]')")
    first, second = _fresh("sksparse_minimal", "cholespy")
    assert first["used"] == "sksparse_minimal" and first["res"] < 1e-6
    np.testing.assert_allclose(first["w"], first["ref"], rtol=1e-10, atol=1e-12)
    assert "cannot both be loaded in one process" in second["error"]
    first, second = _fresh("cholespy", "sksparse_minimal")
    assert first["used"] == "cholespy" and "factorization='cholespy'" in second["error"]


_LAPY = """
import json, sys
import numpy as np
import specdesc
from specdesc.mesh.shapes import icosphere
from lapy import Solver, TriaMesh
m = icosphere(3)
v, f = np.asarray(m.verts), np.asarray(m.triangles)
out = {}
for step in sys.argv[1].split(","):
    if step == "specdesc":
        out["specdesc"] = specdesc.compute_spectrum(m, "cotangent", k=5, cache=False, mass="barycentric").evals.tolist()
    else:
        out["lapy"] = np.sort(Solver(TriaMesh(v, f), lump=True, use_cholmod=True).eigs(k=5)[0]).tolist()
from specdesc.spectrum.compute import solve_counts
out["counts"] = solve_counts()
print(json.dumps(out))
"""


@pytest.mark.parametrize("order", ["specdesc,lapy", "lapy,specdesc"])
def test_lapy_cholmod_solves_beside_specdesc_in_one_process(order):
    """Issue 22: after one specdesc spectrum, LaPy 1.7's CHOLMOD solve failed ('module cholespy has no
    attribute CholeskySolverD'); specdesc must never break another library in the process. Both orders,
    a 642-vertex sphere (the sparse path) with LaPy's own lumped mass, the same eigenvalues."""
    import json
    import subprocess
    import sys

    pytest.importorskip("lapy")
    m = icosphere(3)
    assert not dense_wins(m.n_verts, 5)  # the factorization runs
    out = subprocess.run([sys.executable, "-c", _LAPY, order], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and "already registered" not in out.stderr, out.stderr[-2000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    np.testing.assert_allclose(got["specdesc"][1:], got["lapy"][1:], rtol=1e-9)
    assert got["counts"].get("factorization:simplicial") == 1  # the default, beside LaPy's cholespy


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

    def lossy(prob, opts, m, block, info):
        w, v = real(prob, opts, m, block, info)
        calls.append(m)
        if len(calls) == 1:  # first attempt loses eigenvalue #5
            return np.delete(w, 5), None
        return w, v

    monkeypatch.setattr(backend, "_shift_invert", lossy)
    info = SolveInfo()
    w, _ = eigensolve(A, B, 15, check=True, info=info)
    assert len(calls) == 2 and info.retries == 1 and calls[1] > calls[0]
    assert info.method == "block-lanczos" and info.block == 16  # the retry doubles the block too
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
    with pytest.raises(SpecdescError, match="unknown eigensolver method"):
        eigensolve(A, B, 3, method="lobpcg")


# --- the block Lanczos against ARPACK and dense ---------------------------------------------------
def test_block_matches_arpack_to_1e10_on_10k_vertices():
    """The Shape-DNA and LESI problems at 10k vertices: the two sparse solvers agree to 1e-10."""
    m = blob(5, seed=11)
    for op in ("cotangent", "graph"):
        A, B = get_operator(op)(m)
        ib, ia = SolveInfo(), SolveInfo()
        wb, vb = eigensolve(A, B, 35, n_zero=1, vectors=True, method="block", info=ib)
        wa, _ = eigensolve(A, B, 35, n_zero=1, method="arpack", info=ia)
        assert ib.method == "block-lanczos" and ib.locked == 1
        np.testing.assert_allclose(wb[1:], wa[1:], rtol=1e-10)
        np.testing.assert_allclose(vb.T @ (B @ vb), np.eye(35), atol=1e-8)
        res = A @ vb - (B @ vb) * wb
        assert np.abs(res).max() < 1e-7 * np.abs(A @ vb).max()


def test_block_locks_one_null_vector_per_component():
    from specdesc.mesh.shapes import disjoint_union

    m = disjoint_union(blob(3, seed=12), icosphere(3))  # 1,284 vertices: above DENSE_MAX
    A, B = get_operator("cotangent")(m)
    info = SolveInfo()
    w, v = eigensolve(A, B, 20, vectors=True, method="block", info=info)
    exact = sla.eigh(A.toarray(), B.toarray(), eigvals_only=True, subset_by_index=[0, 19])
    assert info.locked == 2 and w[0] == w[1] == 0.0
    np.testing.assert_allclose(w[2:], exact[2:], rtol=1e-9)
    np.testing.assert_allclose(v.T @ (B @ v), np.eye(20), atol=1e-8)
    # the zero modes are constant on one component and zero on the other
    assert np.allclose(np.abs(A @ v[:, :2]), 0.0, atol=1e-10)


def test_block_without_a_null_space_to_lock():
    """Nothing to lock: the zero mode (if any) is found by Lanczos itself, as its largest Ritz value."""
    # a positive definite A (a Laplacian plus a multiple of B)
    A, B = get_operator("cotangent")(blob(4, seed=13))
    A = (A + 0.5 * B).tocsc()
    info = SolveInfo()
    w, _ = eigensolve(A, B, 25, n_zero=0, method="block", info=info)
    exact = sla.eigh(A.toarray(), B.toarray(), eigvals_only=True, subset_by_index=[0, 24])
    assert info.locked == 0
    np.testing.assert_allclose(w, exact, rtol=1e-10)
    # a PSD A whose null vector is not constant (a Laplacian scaled by a diagonal): no locking
    s_ = np.random.default_rng(0).uniform(0.5, 2.0, A.shape[0])
    L, _ = get_operator("cotangent")(blob(4, seed=13))
    A2 = (sp.diags(s_) @ L @ sp.diags(s_)).tocsc()
    assert backend._null_components(A2) is None
    info = SolveInfo()
    w2, _ = eigensolve(A2, B, 25, method="block", info=info)
    exact2 = sla.eigh(A2.toarray(), B.toarray(), eigvals_only=True, subset_by_index=[0, 24])
    assert info.locked == 0
    assert w2[0] == 0.0
    np.testing.assert_allclose(w2[1:], exact2[1:], rtol=1e-9)


def test_block_needs_a_diagonal_mass():
    A, B = get_operator("cotangent")(blob(4, seed=14), mass="full")
    with pytest.raises(SpecdescError, match="diagonal"):
        eigensolve(A, B, 10, method="block")
    info = SolveInfo()
    w, _ = eigensolve(A, B, 10, info=info)  # auto picks ARPACK
    assert info.method == "arpack"
    exact = sla.eigh(A.toarray(), B.toarray(), eigvals_only=True, subset_by_index=[0, 9])
    np.testing.assert_allclose(w[1:], exact[1:], rtol=1e-9)


def test_block_falls_back_to_arpack_when_it_does_not_converge(monkeypatch, caplog):
    A, B = get_operator("graph")(blob(4, seed=15))
    ref, _ = eigensolve(A, B, 12, method="arpack")
    real = backend.block_lanczos
    monkeypatch.setattr(backend, "block_lanczos", lambda *a, **kw: real(*a, **{**kw, "max_columns": 16}))
    info = SolveInfo()
    with caplog.at_level("INFO"):
        w, _ = eigensolve(A, B, 12, info=info)
    assert info.method == "arpack" and info.fallback and "falling back to ARPACK" in caplog.text
    np.testing.assert_allclose(w, ref, rtol=1e-12, atol=1e-14)
    caplog.clear()
    from specdesc import compute_spectrum

    with caplog.at_level("WARNING"):  # the warning a user sees names the mesh
        compute_spectrum(blob(4, seed=15).renamed("lumpy.off"), "graph", k=12, cache=False)
    assert "lumpy.off: the block Lanczos did not converge on the graph operator" in caplog.text


def test_block_converges_where_converged_pairs_would_drift():
    """The reliability trial's `python -m specdesc demo` mesh: its leading cotangent pairs converge to
    1e-12 early, after which one Gram-Schmidt pass let the basis drift (orthogonality 2e-7), no pair
    met the 1e-9 asked for GPS's eigenvectors and ARPACK took over after 2,800 solves."""
    A, B = get_operator("cotangent")(blob(4, seed=0))
    info = SolveInfo()
    w, v = eigensolve(A, B, 67, vectors=16, n_zero=1, info=info)
    assert info.method == "block-lanczos" and not info.fallback and info.n_solves < 600
    exact, vecs = sla.eigh(A.toarray(), B.toarray(), subset_by_index=[0, 66])
    np.testing.assert_allclose(w[1:], exact[1:], rtol=1e-10)
    np.testing.assert_allclose(v.T @ (B @ v), np.eye(16), atol=1e-10)
    np.testing.assert_allclose(A @ v, (B @ v) * w[:16], atol=1e-8 * w[15])


def test_a_multiplicity_beyond_the_block_size_with_check():
    """Eigenvalue 1 twelve times, more than the 8 copies a block of 8 sees from the start: the
    missing copies grow out of rounding (they have the largest Ritz value), and the inertia check
    confirms the count."""
    rest = 2.0 + 0.05 * np.arange(2000.0)
    values = np.concatenate([np.ones(12), rest])
    A, B = sp.diags(values).tocsc(), sp.identity(values.size, format="csc")
    info = SolveInfo()
    w, _ = eigensolve(A, B, 14, n_zero=0, check=True, method="block", info=info)
    assert info.method == "block-lanczos" and info.inertia_checked
    assert count_below(A, B, 1.5) == 12
    np.testing.assert_allclose(w, np.r_[np.ones(12), rest[:2]], rtol=1e-10)


@pytest.mark.parametrize("method", ["block", "arpack"])
def test_leading_eigenvectors_only(method):
    """vectors=5 gives the 5 leading eigenvectors, as accurate as with vectors=True."""
    A, B = get_operator("cotangent")(blob(4, seed=16))
    w_all, v_all = eigensolve(A, B, 30, vectors=True, method=method)
    w, v = eigensolve(A, B, 30, vectors=5, method=method)
    assert v.shape == (A.shape[0], 5) and v_all.shape == (A.shape[0], 30)
    np.testing.assert_allclose(w[1:], w_all[1:], rtol=1e-10)
    res = A @ v - (B @ v) * w[:5]
    assert np.abs(res).max() < 1e-7 * np.abs(A @ v).max()
    # the same eigenvectors up to sign
    np.testing.assert_allclose(np.abs(np.sum(v * (B @ v_all[:, :5]), axis=0)), 1.0, atol=1e-6)
    assert eigensolve(A, B, 30, vectors=0, method=method)[1] is None
