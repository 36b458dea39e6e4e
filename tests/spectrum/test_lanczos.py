"""The block Lanczos on operators whose spectra are known exactly."""

import numpy as np
import pytest

from specdesc.spectrum import lanczos
from specdesc.spectrum.lanczos import (
    LanczosInfo,
    _check_gap,
    _coefficients,
    _fortran_copy,
    _orthonormal_block,
    _subtract,
    block_lanczos,
)


def diagonal_op(values):
    values = np.asarray(values, dtype=float)

    def op(X):
        return values[:, None] * X

    return op


def test_largest_eigenvalues_of_a_diagonal_operator():
    rng = np.random.default_rng(1)
    values = rng.uniform(0.0, 1.0, 3000)
    info = LanczosInfo()
    theta, X = block_lanczos(diagonal_op(values), 3000, 20, block=4, tol=1e-10, info=info)
    assert info.converged
    np.testing.assert_allclose(theta, np.sort(values)[::-1][:20], rtol=1e-12)
    np.testing.assert_allclose(X.T @ X, np.eye(20), atol=1e-12)
    # Ritz vectors are eigenvectors: each one is concentrated on the index of its value
    top = np.argsort(values)[::-1][:20]
    np.testing.assert_allclose(np.abs(X[top, np.arange(20)]), 1.0, atol=1e-8)


def test_a_multiplicity_up_to_the_block_size_is_found_whole():
    """Eigenvalue 1 eight times, block size 8: the random start block sees all eight copies."""
    rng = np.random.default_rng(4)
    values = np.concatenate([np.ones(8), 1.0 / (2.0 + np.arange(3000.0))])
    rng.shuffle(values)
    info = LanczosInfo()
    theta, X = block_lanczos(diagonal_op(values), values.size, 12, block=8, tol=1e-10, info=info)
    assert info.converged
    np.testing.assert_allclose(theta, np.sort(values)[::-1][:12], rtol=1e-10)
    np.testing.assert_allclose(X.T @ X, np.eye(12), atol=1e-10)


def test_an_exhausted_krylov_space_is_refilled_with_new_directions():
    """Three distinct values (multiplicities 2, 3, 1000) and blocks of 4: the third block of the
    Krylov space is rank deficient (at most 2 + 3 + 4 directions exist), so the step must bring
    in new random directions, orthogonal to everything, and the Krylov relation must stay exact."""
    values = np.concatenate([np.full(2, 1.0), np.full(3, 0.5), np.full(1000, 0.25)])
    info = LanczosInfo()
    theta, X = block_lanczos(diagonal_op(values), values.size, 5, block=4, tol=1e-10, info=info)
    assert info.converged
    np.testing.assert_allclose(theta, [1.0] * 2 + [0.5] * 3, rtol=1e-10)
    np.testing.assert_allclose(X.T @ X, np.eye(5), atol=1e-10)
    np.testing.assert_allclose(values[:, None] * X, X * theta, atol=1e-9)


def test_locked_vectors_are_never_returned():
    values = np.linspace(1.0, 0.0, 2000)
    values[:3] = 10.0  # three dominant directions, given as locked
    locked = np.eye(2000)[:, :3]
    theta, X = block_lanczos(diagonal_op(values), 2000, 10, block=5, tol=1e-10, locked=locked)
    np.testing.assert_allclose(theta, values[3:13], rtol=1e-10)
    assert np.abs(locked.T @ X).max() < 1e-12


def test_thick_restart_gives_the_same_answer():
    values = 1.0 / (1.0 + np.arange(4000.0))  # shift-invert-like: theta_i = 1 / lambda_i, lambda_i ~ i
    ref, _ = block_lanczos(diagonal_op(values), 4000, 15, block=4, tol=1e-11)
    info = LanczosInfo()
    theta, _ = block_lanczos(diagonal_op(values), 4000, 15, block=4, tol=1e-11, max_basis=40, info=info)
    assert info.restarts > 0 and info.converged
    np.testing.assert_allclose(theta, values[:15], rtol=1e-11)
    np.testing.assert_allclose(theta, ref, rtol=1e-11)


def test_gives_up_after_max_columns():
    values = 1.0 - np.arange(5000) * 1e-6  # no gap: slow convergence
    info = LanczosInfo()
    block_lanczos(diagonal_op(values), 5000, 10, block=4, tol=1e-14, max_columns=40, info=info)
    assert not info.converged and info.columns <= 44


def test_orthonormal_block_on_a_rank_deficient_block():
    rng = np.random.default_rng(3)
    V, _ = np.linalg.qr(rng.standard_normal((500, 6)))
    W = rng.standard_normal((500, 2))
    W = np.hstack([W, W @ [[1.0], [2.0]], np.zeros((500, 1))])  # rank 2 of 4
    W -= V @ (V.T @ W)
    P, R = _orthonormal_block(W, V, rng)
    np.testing.assert_allclose(P.T @ P, np.eye(4), atol=1e-12)
    assert np.abs(V.T @ P).max() < 1e-12
    np.testing.assert_allclose(P @ R, W, atol=1e-10)


@pytest.mark.parametrize("order", ["F", "C"])
def test_gram_schmidt_kernels_against_plain_products(order):
    """``V^T W`` and the in-place ``W -= V C`` agree with numpy's products, whatever W's layout (BLAS
    writes into a Fortran-ordered W; a C-ordered one still gets the result)."""
    rng = np.random.default_rng(4)
    V = np.asfortranarray(rng.standard_normal((300, 40)))[:, :25]  # a column prefix, as the solver's basis
    W = np.array(rng.standard_normal((300, 6)), order=order)
    W0 = W.copy()
    C = _coefficients(V, W)
    np.testing.assert_allclose(C, V.T @ W0, rtol=1e-13, atol=1e-12)
    _subtract(W, V, C)
    np.testing.assert_allclose(W, W0 - V @ (V.T @ W0), rtol=1e-12, atol=1e-11)


@pytest.mark.parametrize("order", ["F", "C"])
def test_the_chunked_fortran_copy_is_a_fresh_fortran_array_of_the_same_values(order):
    X = np.asarray(np.random.default_rng(3).standard_normal((10001, 7)), order=order)  # chunks of 4096 and a rest
    Y = _fortran_copy(X)
    assert Y.flags.f_contiguous and not np.shares_memory(X, Y)
    np.testing.assert_array_equal(Y, X)


def test_cholesky_qr_path_keeps_its_input_and_spans_it():
    rng = np.random.default_rng(5)
    V = np.zeros((400, 0))
    W = np.asfortranarray(rng.standard_normal((400, 8)))
    W0 = W.copy()
    P, R = _orthonormal_block(W, V, rng)
    np.testing.assert_array_equal(W, W0)  # the fallback to Householder QR needs W unchanged
    np.testing.assert_allclose(P.T @ P, np.eye(8), atol=1e-14)
    np.testing.assert_allclose(P @ R, W0, atol=1e-12)
    np.testing.assert_allclose(np.tril(R, -1), 0.0, atol=0)  # upper triangular


def test_eigenvalues_only_form_no_ritz_vectors_and_an_int_forms_the_leading_ones():
    values = np.random.default_rng(1).uniform(0.0, 1.0, 3000)
    theta, X = block_lanczos(diagonal_op(values), 3000, 20, block=4, tol=1e-10, vectors=False)
    assert X is None
    np.testing.assert_allclose(theta, np.sort(values)[::-1][:20], rtol=1e-12)
    with_vectors, X = block_lanczos(diagonal_op(values), 3000, 20, block=4, tol=1e-10)
    np.testing.assert_array_equal(theta, with_vectors)  # the same iteration, only the last product skipped
    _, X5 = block_lanczos(diagonal_op(values), 3000, 20, block=4, tol=1e-10, vectors=5)
    assert X5.shape == (3000, 5)
    np.testing.assert_allclose(X5, X[:, :5], rtol=0, atol=1e-14)  # the leading Ritz vectors (largest values)


def test_check_gap_is_half_the_steps_the_last_rate_predicts():
    # the worst residual ratio fell 1e6 -> 1e4 in two steps: 10x a step, 4 steps to go, checked after 2
    assert _check_gap((10, 1e6), 12, 1e4) == 2
    assert _check_gap(None, 12, 1e4) == 1  # no rate yet
    assert _check_gap((10, 1e4), 12, 2e4) == 1  # no progress
    assert _check_gap((10, 1e4), 11, 1.0 + 1e-9) == 1  # about to converge
    assert _check_gap((10, 1e12), 11, 1e11) == 5  # 11 steps to go
    assert _check_gap((10, 1e40), 11, 1e39) == lanczos.MAX_CHECK_GAP  # 39 to go, capped


def test_spaced_convergence_checks_skip_most_projected_solves_and_find_the_same_pairs(monkeypatch):
    """Checks at half the predicted distance: about a third of them, and on a spectrum like a shift-invert
    Laplacian's (theta_i = 1 / lambda_i), with restarts, the same number of columns as checking at every step."""
    values = 1.0 / (1.0 + np.arange(4000.0))
    runs = {}
    for gap in (1, lanczos.MAX_CHECK_GAP):
        monkeypatch.setattr(lanczos, "MAX_CHECK_GAP", gap)
        info = LanczosInfo()
        theta, X = block_lanczos(diagonal_op(values), 4000, 15, block=4, tol=1e-10, max_basis=40, info=info)
        assert info.converged and info.restarts > 0
        np.testing.assert_allclose(theta, values[:15], rtol=1e-12)
        runs[gap] = (info, theta)
    every, spaced = runs[1][0], runs[lanczos.MAX_CHECK_GAP][0]
    assert every.checks == every.steps - (15 + 3) // 4 + 1  # from the step where j >= m on, every step
    assert spaced.checks < every.checks / 2
    assert spaced.columns == every.columns
    np.testing.assert_array_equal(runs[1][1], runs[lanczos.MAX_CHECK_GAP][1])


def test_rejects_impossible_requests():
    with pytest.raises(ValueError):
        block_lanczos(diagonal_op(np.ones(10)), 10, 10, block=4)


def test_a_start_block_sets_the_block_and_converges_to_the_same_values():
    rng = np.random.default_rng(5)
    values = 1.0 / (1.0 + np.arange(2000.0))  # the shape of a shift-inverted Laplacian's spectrum
    rng.shuffle(values)
    top = np.argsort(values)[::-1][:12]
    near = np.zeros((2000, 12))
    near[top, np.arange(12)] = 1.0
    near += 1e-3 * rng.standard_normal(near.shape)  # a nearby problem's eigenvectors
    warm, cold = LanczosInfo(), LanczosInfo()
    tw, _ = block_lanczos(diagonal_op(values), 2000, 12, tol=1e-8, vectors=False, info=warm, start=near)
    tc, _ = block_lanczos(diagonal_op(values), 2000, 12, block=4, tol=1e-8, vectors=False, info=cold)
    np.testing.assert_allclose(tw, np.sort(values)[::-1][:12], rtol=1e-12)
    np.testing.assert_allclose(tw, tc, rtol=1e-12)
    assert warm.columns % 12 == 0  # the block is the start's width


def test_an_owned_fortran_block_is_used_as_it_is_and_an_unowned_one_is_copied():
    X = np.asfortranarray(np.arange(12.0).reshape(6, 2))
    assert _fortran_copy(X, owned=True) is X
    assert _fortran_copy(X) is not X
    C = np.arange(12.0).reshape(6, 2)  # C-ordered: copied into Fortran order even when owned
    out = _fortran_copy(C, owned=True)
    assert out is not C and out.flags.f_contiguous


def test_an_owned_operator_result_is_overwritten_without_changing_the_answer():
    """op_owned lets the iteration overwrite what op returns: with an op that returns new
    Fortran-ordered arrays, the pairs are those of the copying run."""
    rng = np.random.default_rng(4)
    values = rng.uniform(0.0, 1.0, 2000)

    def op(X):
        return np.asfortranarray(values[:, None] * X)

    a, Xa = block_lanczos(op, 2000, 12, block=4, tol=1e-10)
    b, Xb = block_lanczos(op, 2000, 12, block=4, tol=1e-10, op_owned=True)
    np.testing.assert_allclose(b, a, rtol=1e-13)
    np.testing.assert_allclose(b, np.sort(values)[::-1][:12], rtol=1e-12)
    np.testing.assert_allclose(np.abs(Xb.T @ Xa), np.eye(12), atol=1e-8)
