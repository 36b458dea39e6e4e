import numpy as np
import pytest

from specdesc import Mesh, SpecdescError
from specdesc.mesh.shapes import blob, icosphere, torus
from specdesc.operators import OPERATORS, get_operator


@pytest.mark.parametrize("name", ["cotangent", "graph", "robust"])
def test_operator_properties(name):
    """Symmetric A with zero row sums (constants in the kernel), PSD; B symmetric positive."""
    m = blob(2, seed=3)
    A, B = get_operator(name)(m)
    assert abs(A - A.T).max() < 1e-12 and abs(B - B.T).max() < 1e-14
    np.testing.assert_allclose(np.asarray(A.sum(axis=1)).ravel(), 0, atol=1e-10 * abs(A).max())
    assert (B.diagonal() > 0).all()
    w = np.linalg.eigvalsh(A.toarray())
    assert w.min() > -1e-10 * w.max()


def test_graph_weights_by_hand():
    """Two triangles sharing an edge, weights computed from the paper's formula by hand."""
    v = np.array([[0, 0, 0], [2, 0, 0], [0, 1, 0], [2, 1, 0]], float)
    m = Mesh(v, [[0, 1, 2], [1, 3, 2]])
    A, B = get_operator("graph")(m)
    d2 = {(0, 1): 4.0, (0, 2): 1.0, (1, 2): 5.0, (1, 3): 1.0, (2, 3): 4.0}
    t = 2 * 5.0  # 2 * dmax^2, dmax^2 = 5 (the diagonal 1-2)
    W = np.zeros((4, 4))
    for (i, j), dd in d2.items():
        W[i, j] = W[j, i] = np.exp(-dd / t)
    D = np.diag(W.sum(1))
    np.testing.assert_allclose(A.toarray(), D - W, rtol=1e-14)
    np.testing.assert_allclose(B.toarray(), D, rtol=1e-14)
    assert W[W > 0].min() >= np.exp(-0.5) - 1e-15  # the paper's bound on the weights
    A2, _ = get_operator("graph")(m, t=1.0)
    assert A2[0, 1] == pytest.approx(-np.exp(-4.0))


def test_graph_uses_quad_sides_not_diagonals():
    q = torus(6, 5, quads=True)
    A, _ = get_operator("graph")(q)
    assert (A.nnz - q.n_verts) == 2 * len(q.edges) == 4 * 30
    At, _ = get_operator("graph")(torus(6, 5))
    assert (At.nnz - q.n_verts) == 2 * 3 * 30


def test_cotangent_matches_lapy_stiffness_and_mass():
    lapy = pytest.importorskip("lapy")
    m = blob(2, seed=4)
    A, B = get_operator("cotangent")(m, mass="barycentric")
    s = lapy.Solver(lapy.TriaMesh(np.asarray(m.verts), np.asarray(m.triangles)), lump=True)
    np.testing.assert_allclose(A.toarray(), s.stiffness.toarray(), atol=1e-12)
    np.testing.assert_allclose(B.toarray(), s.mass.toarray(), atol=1e-14)
    _, Bf = get_operator("cotangent")(m, mass="full")
    sf = lapy.Solver(lapy.TriaMesh(np.asarray(m.verts), np.asarray(m.triangles)), lump=False)
    np.testing.assert_allclose(Bf.toarray(), sf.mass.toarray(), atol=1e-14)


def test_mass_totals_equal_area():
    m = icosphere(3)
    for mass in ("voronoi", "barycentric", "full"):
        _, B = get_operator("cotangent")(m, mass=mass)
        assert B.sum() == pytest.approx(m.area, rel=1e-12)


def test_operator_parameter_errors():
    m = icosphere(1)
    with pytest.raises(SpecdescError, match="no parameter"):
        get_operator("graph")(m, sigma=3)
    with pytest.raises(SpecdescError, match="mass must be one of 'voronoi', 'barycentric', 'full', got 'lumpy'"):
        get_operator("cotangent")(m, mass="lumpy")
    with pytest.raises(SpecdescError, match="unknown operator"):
        get_operator("cotangant")
    assert set(OPERATORS.names()) >= {"cotangent", "graph", "robust"}


def test_degenerate_faces_are_reported_not_propagated():
    v = [[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]]
    m = Mesh(v, [[0, 1, 2], [0, 1, 3]], name="sliver.off")
    with pytest.raises(SpecdescError, match="non-finite") as ei:
        get_operator("cotangent")(m)
    assert "sliver.off" in str(ei.value)


def test_optional_dependency_message_names_the_package(monkeypatch):
    """An optional package (here dask.distributed, for compute backend 'dask') missing is named, with
    the pip command; robust-laplacian is a regular dependency now, not optional."""
    import sys

    from specdesc.pipeline import compute_features
    from specdesc.datasets import Synthetic

    monkeypatch.setitem(sys.modules, "distributed", None)  # makes `import distributed` fail
    with pytest.raises(SpecdescError, match=r"pip install dask\[distributed\]"):
        compute_features(Synthetic(n_classes=1, per_class=2), ["lesi"], n_jobs=2, backend="dask", cache=False)
