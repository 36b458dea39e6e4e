"""The operators on point clouds: the kNN graph, robust's point-cloud Laplacian, cotangent's refusal,
and degenerate clouds; each against an analytic spectrum or an independent construction."""

import numpy as np
import pytest
import scipy.sparse as sp

import specdesc
from specdesc import OPERATORS, PointCloud, SpecdescError, compute_spectrum, describe, sample_points
from specdesc.mesh.shapes import blob, icosphere
from specdesc.operators import get_operator
from specdesc.operators.graph import knn_edges
from specdesc.spectrum import compute as compute_mod


def sphere_points(n, seed=0):
    p = np.random.default_rng(seed).normal(size=(n, 3))
    return PointCloud(p / np.linalg.norm(p, axis=1)[:, None], name=f"sphere{n}")


def test_operators_declare_the_kinds_they_take_and_each_kinds_parameters():
    assert get_operator("cotangent").kinds == ("mesh",)
    assert get_operator("graph").kinds == get_operator("robust").kinds == ("mesh", "pointcloud")
    g = get_operator("graph")
    assert g.parameters("mesh") == {"t": None, "t_rule": "dmax", "alpha": 0.0}
    assert g.parameters("pointcloud") == {"n_neighbors": 10, "t": None, "t_rule": "dmax", "alpha": 0.0}
    assert get_operator("robust").parameters("pointcloud") == {"mollify_factor": 1e-5, "n_neighbors": 30}
    assert OPERATORS.parameters("graph") == {"t": None, "t_rule": "dmax", "alpha": 0.0, "n_neighbors": 10}  # union
    with pytest.raises(SpecdescError, match="operator 'graph' has no parameter k;"):
        g.resolve({"k": 5})


def test_a_point_cloud_parameter_is_ignored_on_a_mesh(small_blob):
    a = compute_spectrum(small_blob, "graph", n_nonzero=8, cache=False)
    b = compute_spectrum(small_blob, "graph", n_nonzero=8, cache=False, n_neighbors=25)
    np.testing.assert_array_equal(a.evals, b.evals)
    assert b.params == {"t": None, "t_rule": "dmax", "alpha": 0.0}


def test_knn_graph_is_the_symmetrized_neighbour_graph_and_counts_components():
    rng = np.random.default_rng(4)
    p = np.r_[rng.normal(size=(60, 3)), rng.normal(size=(40, 3)) + [50.0, 0, 0]]  # two far clusters
    cloud = PointCloud(p, name="two")
    A, B = get_operator("graph")(cloud, n_neighbors=5)
    assert abs(A - A.T).max() == 0 and np.allclose(np.asarray(A.sum(axis=1)).ravel(), 0, atol=1e-12)
    np.testing.assert_allclose(B.diagonal(), -(A - sp.diags(A.diagonal())).sum(axis=1).A.ravel())
    # every edge: one end among the other's 5 nearest (brute force), and every such pair an edge
    d = np.linalg.norm(p[:, None] - p[None], axis=2)
    near = np.argsort(d, axis=1)[:, 1:6]
    want = {tuple(sorted((i, int(j)))) for i in range(100) for j in near[i]}
    assert set(map(tuple, knn_edges(p, 5))) == want
    s = compute_spectrum(cloud, "graph", n_nonzero=3, cache=False, n_neighbors=5)
    assert s.n_components == 2 and np.all(s.evals[:2] == 0) and s.evals[2] > 1e-6
    assert s.cleaning["n_components"] == 2 and np.isnan(s.area)
    # the heat weights follow the paper's rule on the kNN edges: t = 2 dmax^2
    e = knn_edges(p, 5)
    d2 = ((p[e[:, 0]] - p[e[:, 1]]) ** 2).sum(axis=1)
    np.testing.assert_allclose(-A[e[:, 0], e[:, 1]].A1, np.exp(-d2 / (2 * d2.max())))


def test_knn_graph_of_an_evenly_sampled_segment_has_the_segments_spectrum():
    """The Neumann Laplacian of a segment: eigenvalues (m pi / L)^2, ratios 1 : 4 : 9 : 16."""
    x = np.linspace(0, 1, 400)
    line = PointCloud(np.c_[x, np.zeros(400), np.zeros(400)], name="line")
    ev = compute_spectrum(line, "graph", n_nonzero=4, n_neighbors=2, cache=False).nonzero()
    np.testing.assert_allclose(ev / ev[0], [1, 4, 9, 16], rtol=1e-4)  # measured 4e-5


def test_robust_point_cloud_spectrum_of_the_unit_sphere():
    """l(l+1) with multiplicity 2l+1, l = 1..3: measured 4.7-5.4% low at 10,000 uniform points."""
    s = compute_spectrum(sphere_points(10_000), "robust", n_nonzero=15, cache=False)
    ratio = s.nonzero() / np.repeat([2.0, 6.0, 12.0], [3, 5, 7])
    assert (ratio > 0.94).all() and (ratio < 1.0).all(), ratio
    assert abs(s.area / (4 * np.pi) - 1) < 2e-3  # the lumped mass sums to the area (measured 6e-4)


def test_robust_point_cloud_spectrum_of_a_flat_square():
    """A coplanar cloud is a surface: the unit square's Neumann spectrum pi^2 (1, 1, 2, 4, 4, 5),
    measured within 3.9% at 4,000 points (the boundary's cells are the error)."""
    rng = np.random.default_rng(0)
    sq = PointCloud(np.c_[rng.random((4000, 2)), np.zeros(4000)], name="square")
    ev = compute_spectrum(sq, "robust", n_nonzero=6, cache=False).nonzero() / np.pi**2
    np.testing.assert_allclose(ev, [1, 1, 2, 4, 4, 5], rtol=0.05)


def test_robust_on_a_cloud_is_invariant_to_rigid_motion_and_order():
    """robust-laplacian alone moved 1.8% under a translation and 7e-5 under a shuffle (measured):
    the operator centres and orders the points itself."""
    from specdesc.testing import moved, renumbered

    pc = sample_points(blob(3, seed=1), 1500, seed=0)
    ref = compute_spectrum(pc, "robust", n_nonzero=10, cache=False).evals
    for other in (moved(pc), renumbered(pc)):
        np.testing.assert_allclose(compute_spectrum(other, "robust", n_nonzero=10, cache=False).evals, ref,
                                   rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("mesh,k,bound", [(icosphere(4), 6, 0.03), (icosphere(4), 10, 0.1),
                                           (blob(4, seed=1), 6, 0.03), (blob(4, seed=1), 10, 0.1)],
                         ids=["sphere-k6", "sphere-k10", "blob-k6", "blob-k10"])
def test_lesi_of_a_meshs_vertices_as_a_cloud_is_close_to_lesi_of_the_mesh(mesh, k, bound):
    """Measured max |difference| over the 33 log-normalized values: 0.014 (sphere and blob, k=6)
    and 0.055 / 0.058 (k=10). With k=6 the kNN graph of a near-regular triangulation is nearly its
    1-ring (valence 6); with k=10 it adds 2-ring edges, but both graphs' Laplacians approximate the
    same Laplace-Beltrami operator up to a constant factor, which the log-normalization cancels."""
    a = describe(mesh, "lesi", cache=False)
    b = describe(sample_points(mesh, method="vertices"), "lesi", cache=False, operator_params={"n_neighbors": k})
    assert np.abs(a - b).max() < bound


def test_cotangent_refuses_a_point_cloud_before_any_work(monkeypatch):
    calls = []
    monkeypatch.setattr(compute_mod, "eigensolve", lambda *a, **k: calls.append(1))
    monkeypatch.setattr(compute_mod, "clean_shape", lambda *a, **k: calls.append(1))
    with pytest.raises(SpecdescError, match="sphere500: the cotangent operator needs a mesh, not a point cloud: "
                                            "use operator 'robust'"):
        describe(sphere_points(500), "shapedna", cache=False)
    assert not calls


@pytest.mark.parametrize("points,operator,params,fault", [
    (np.c_[np.arange(40.0), np.zeros(40), np.zeros(40)], "robust", {}, "the points are collinear"),
    (sphere_points(20).points, "robust", {}, "20 points: the robust point-cloud Laplacian with n_neighbors=30"),
    (sphere_points(8).points, "graph", {}, "8 points: a 10-nearest-neighbour graph needs at least 11"),
])
def test_degenerate_clouds_get_a_clear_error_naming_the_shape(points, operator, params, fault):
    with pytest.raises(SpecdescError) as ei:
        compute_spectrum(PointCloud(points, name="bad cloud"), operator, n_nonzero=3, cache=False, **params)
    assert str(ei.value).startswith("bad cloud: ") and fault in str(ei.value), str(ei.value)


@pytest.mark.parametrize("params,fault", [
    ({"n_neighbors": 0}, "operator 'graph': n_neighbors must be an integer >= 1, got 0"),
    ({"t_rule": "mean"}, "operator 'graph': t_rule must be one of 'dmax', 'median', got 'mean'"),
])
def test_bad_operator_parameters_are_refused_before_the_cloud_is_read(params, fault, monkeypatch):
    from specdesc.mesh import clean

    monkeypatch.setattr(clean, "clean_points", lambda *a, **k: pytest.fail("the cloud was looked at"))
    with pytest.raises(SpecdescError, match=fault):
        compute_spectrum(sphere_points(40), "graph", n_nonzero=3, cache=False, **params)


def test_fewer_points_than_eigenvalues_is_an_error_naming_the_cloud():
    with pytest.raises(SpecdescError, match=r"sphere40: asked for 40 nonzero eigenvalues \(\+1 zero modes\), "
                                            r"but the point cloud has only 40 points"):
        compute_spectrum(sphere_points(40), "graph", n_nonzero=40, cache=False)


def test_point_cloud_spectra_are_cached_under_their_own_key(tmp_path):
    pc = sphere_points(800)
    a = compute_spectrum(pc, "robust", n_nonzero=5, cache=tmp_path)
    b = compute_spectrum(pc, "robust", n_nonzero=5, cache=tmp_path)
    np.testing.assert_array_equal(a.evals, b.evals)
    assert len(list(tmp_path.rglob("*.npz"))) == 1
    compute_spectrum(pc, "robust", n_nonzero=5, cache=tmp_path, n_neighbors=20)
    assert len(list(tmp_path.rglob("*.npz"))) == 2


def test_registering_a_second_kind_must_agree_with_the_first():
    from specdesc.operators import register_operator

    @register_operator("scratch_op_for_kinds")
    def mesh_side(mesh, *, w: float = 1.0):
        return sp.eye(mesh.n_verts), sp.eye(mesh.n_verts)

    try:
        with pytest.raises(SpecdescError, match="parameter w defaults to 2.0 for pointcloud, 1.0"):
            register_operator("scratch_op_for_kinds", kind="pointcloud")(lambda cloud, *, w=2.0: None)
        with pytest.raises(SpecdescError, match="area_mass=False for pointcloud"):
            register_operator("scratch_op_for_kinds", kind="pointcloud", area_mass=False)(lambda c: None)
        assert get_operator("scratch_op_for_kinds").kinds == ("mesh",)
    finally:
        OPERATORS._items.pop("scratch_op_for_kinds")


def test_every_descriptor_runs_on_a_point_cloud_file(tmp_path):
    path = specdesc.write_shape(sample_points(blob(3, seed=2), 1500, seed=1), tmp_path / "b.xyz")
    for name in specdesc.DESCRIPTORS.names():
        op = "graph" if specdesc.DESCRIPTORS.get(name).default_operator == "graph" else "robust"
        if getattr(specdesc.DESCRIPTORS.get(name), "needs_fit", False):  # a bag: fitted on the cloud's own sample
            d = specdesc.build_descriptor(name, operator=op, n_words=4, n_samples=50)
            x = describe(path, d.fit([describe(path, d.sampler(), cache=False)]), cache=False)
        else:
            x = describe(path, name, operator=op, cache=False)
        assert np.isfinite(x).all()


def test_a_cloud_whose_knn_graph_falls_apart_is_reported(caplog):
    rng = np.random.default_rng(4)
    p = np.r_[rng.normal(size=(60, 3)), rng.normal(size=(40, 3)) + [50.0, 0, 0]]
    with caplog.at_level("WARNING", logger="specdesc"):
        s = compute_spectrum(PointCloud(p, name="two"), "graph", n_nonzero=3, cache=False, n_neighbors=5)
    assert s.n_components == 2
    assert "two: the graph operator's neighbourhood graph has 2 connected components" in caplog.text
    assert "raise n_neighbors" in caplog.text
