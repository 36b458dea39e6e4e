"""The geometric nested dissection (specdesc.spectrum.ordering) and where the factorization uses it."""

import numpy as np
import pytest
import scipy.sparse as sp

from specdesc.mesh.shapes import icosphere, torus
from specdesc.operators import get_operator
from specdesc.spectrum.backend import SolveInfo, eigensolve
from specdesc.spectrum.ordering import kd_nested_dissection

pytest.importorskip("cvxopt")


def _shifted(mesh):
    A, B = get_operator("cotangent")(mesh)
    return sp.csc_matrix(A + 1e-3 * B)


@pytest.mark.parametrize("triangle", ["both", "lower"])
def test_it_is_a_permutation_with_separators_last(triangle):
    m = icosphere(4)
    M = _shifted(m) if triangle == "both" else sp.tril(_shifted(m))
    perm = kd_nested_dissection(M, m.verts, leaf=16)
    assert np.array_equal(np.sort(perm), np.arange(m.n_verts))
    # the last vertices eliminated (the top separator) cut the sphere in two: removing them leaves two
    # pieces of about half the vertices each
    from scipy.sparse.csgraph import connected_components

    G = sp.csr_matrix(m.adjacency())
    for top in range(10, int(3 * np.sqrt(m.n_verts)), 10):  # a separator of O(sqrt(n)) vertices
        keep = np.ones(m.n_verts, bool)
        keep[perm[-top:]] = False
        n, labels = connected_components(G[keep][:, keep], directed=False)
        if n >= 2:
            break
    assert n >= 2
    big = np.sort(np.bincount(labels))[-2:]
    assert big.min() > 0.3 * m.n_verts


def test_a_sphere_takes_the_dissection_and_a_tube_keeps_amd():
    """The reason for the ordering: on a surface that is two-dimensional everywhere the dissection's
    factorization is cheaper than AMD's; on a long thin tube AMD's is, and it is kept."""
    from specdesc.spectrum.cholmod import SupernodalCholesky

    sphere = icosphere(6)  # 40,962 vertices
    F = SupernodalCholesky(_shifted(sphere), coords=sphere.verts)
    assert F.ordering == "nested-dissection" and F.orderings["nested-dissection"] < 0.7 * F.orderings["amd"]
    tube = torus(2000, 6, R=50.0, r=0.5)  # 12,000 vertices, a thin ring
    T = SupernodalCholesky(_shifted(tube), coords=tube.verts)
    assert T.ordering == "amd" and set(T.orderings) == {"amd"}  # AMD is cheap here: nothing else tried
    b = np.random.default_rng(0).standard_normal(sphere.n_verts)
    M = _shifted(sphere)
    np.testing.assert_allclose(M @ F.solve(b), b, rtol=0, atol=1e-8 * np.abs(b).max())


def test_the_ordering_does_not_change_the_eigenvalues():
    m = icosphere(6)
    A, B = get_operator("cotangent")(m, mass="barycentric")
    with_info, plain_info = SolveInfo(), SolveInfo()
    w1, _ = eigensolve(A, B, 20, coords=m.verts, info=with_info)
    w0, _ = eigensolve(A, B, 20, info=plain_info)
    assert with_info.ordering == "nested-dissection" and plain_info.ordering == "amd"
    np.testing.assert_allclose(w1[1:], w0[1:], rtol=1e-11)
    exact = np.array([l * (l + 1) for l in range(5) for _ in range(2 * l + 1)])[:20]
    np.testing.assert_allclose(w1[1:], exact[1:], rtol=2e-3)  # the sphere's l(l+1), to its discretization
