"""The LLE operator against scikit-learn's reconstruction weights and a dense solve."""

import numpy as np
import pytest

from specdesc import SpecdescError, compute_spectrum, describe, sample_points
from specdesc.mesh.shapes import blob
from specdesc.operators import get_operator


def test_point_cloud_weights_are_scikit_learns():
    from sklearn.manifold._locally_linear import barycenter_kneighbors_graph

    pc = sample_points(blob(3, seed=1), 800, seed=0)
    A, B = get_operator("lle")(pc, n_neighbors=10)
    R = np.eye(800) - barycenter_kneighbors_graph(pc.points, 10, reg=1e-3).toarray()
    np.testing.assert_allclose(A.toarray(), R.T @ R, atol=1e-12)  # measured 1.7e-14
    np.testing.assert_array_equal(B.toarray(), np.eye(800))
    dense = np.linalg.eigvalsh(R.T @ R)[:12]
    s = compute_spectrum(pc, "lle", k=12, cache=False)
    np.testing.assert_allclose(s.evals[1:], dense[1:], rtol=1e-8)  # measured 1.6e-11
    assert s.evals[0] == 0 and s.n_components == 1


def test_mesh_weights_rebuild_each_vertex_from_its_one_ring(small_blob):
    """Row i of W solves (Z Z^T + reg tr I) w = 1 over the 1-ring, normalized; checked by hand for a few."""
    A, _ = get_operator("lle")(small_blob)
    adj = small_blob.adjacency().tocsr()
    v = small_blob.verts
    M = A.toarray()
    W = np.zeros_like(M)
    for i in range(small_blob.n_verts):
        nb = adj.indices[adj.indptr[i]:adj.indptr[i + 1]]
        Z = v[nb] - v[i]
        C = Z @ Z.T
        C += 1e-3 * np.trace(C) * np.eye(len(nb))
        w = np.linalg.solve(C, np.ones(len(nb)))
        W[i, nb] = w / w.sum()
    R = np.eye(len(W)) - W
    np.testing.assert_allclose(M, R.T @ R, atol=1e-12)
    np.testing.assert_allclose(M.sum(axis=1), 0, atol=1e-12)  # the constants are the null space


def test_lle_is_unchanged_by_scaling_and_fails_clearly(small_blob):
    a = describe(small_blob, "lle", cache=False)
    b = describe(small_blob.with_verts(5.0 * small_blob.verts + 1.0), "lle", cache=False)
    np.testing.assert_allclose(a, b, rtol=1e-8, atol=1e-10)
    with pytest.raises(SpecdescError, match="operator .lle.: reg must be a number > 0, got 0"):
        describe(small_blob, "lle", cache=False, operator_params={"reg": 0})
