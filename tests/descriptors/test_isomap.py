"""Landmark Isomap: the flat rectangle's MDS, invariances, and the shape-reading path."""

import numpy as np
import pytest

from specdesc import DESCRIPTORS, Mesh, PointCloud, SpecdescError, describe, describe_many
from specdesc.mesh.shapes import blob


def rectangle_cloud(n=3000, seed=0) -> PointCloud:
    rng = np.random.default_rng(seed)
    return PointCloud(np.c_[3 * rng.random(n), rng.random(n), np.zeros(n)], name="1 x 3 rectangle")


def test_flat_rectangle_gives_the_ratio_of_its_variances():
    """Classical MDS of a flat 1 x 3 rectangle's geodesics (= Euclidean distances): eigenvalues in the
    ratio of the coordinates' variances, 3^2 = 9. Measured on 3,000 uniform points (kNN geodesics,
    k = 10): 8.52 with 300 landmarks, 8.73 with 600, 7.66 with 100 (farthest-point sampling puts
    more landmarks on the boundary, which the larger sets dilute; kNN paths add 1-3%)."""
    x = describe(rectangle_cloud(), "isomap", cache=False, n_eigs=3, n_landmarks=300)
    assert x[0] == 1.0 and abs(1 / x[1] - 9) < 0.08 * 9, 1 / x[1]
    assert x[2] < 0.05 * x[1]  # flat: the third dimension is noise


def test_a_regular_grid_mesh_bends_the_geodesics():
    """Dijkstra over a grid's edges with one diagonal per square overestimates the other diagonal's
    distances by up to sqrt(2): measured ratio 4.30 on a 61 x 21 grid, far from 9. A documented limit
    of edge-graph geodesics, held here so that a change in it shows."""
    nx, ny = 61, 21
    xs, ys = np.meshgrid(np.linspace(0, 3, nx), np.linspace(0, 1, ny), indexing="ij")
    v = np.c_[xs.ravel(), ys.ravel(), np.zeros(nx * ny)]
    i, j = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), indexing="ij")
    a, b, c, d = (i * ny + j).ravel(), ((i + 1) * ny + j).ravel(), ((i + 1) * ny + j + 1).ravel(), (i * ny + j + 1).ravel()
    m = Mesh(v, np.r_[np.c_[a, b, c], np.c_[a, c, d]], name="grid")
    ratio = 1 / describe(m, "isomap", cache=False, n_eigs=2)[1]
    assert 3.8 < ratio < 4.8, ratio


def test_scale_and_pieces(small_blob):
    a = describe(small_blob, "isomap", cache=False)
    np.testing.assert_allclose(describe(small_blob.with_verts(7 * small_blob.verts), "isomap", cache=False), a,
                               rtol=1e-10)
    # a second, smaller piece far away does not change the description of the largest
    other = blob(1, seed=3)
    two = Mesh(np.r_[small_blob.verts, other.verts + 100], np.r_[small_blob.faces, other.faces + small_blob.n_verts])
    np.testing.assert_allclose(describe(two, "isomap", cache=False), a, rtol=1e-10)


def test_isomap_reads_the_shape_and_only_the_graph_operator(small_blob):
    assert DESCRIPTORS.get("isomap").operators() == ["graph"]
    from specdesc.spectrum import ShapeRequest

    req = DESCRIPTORS.get("isomap")().request()
    assert isinstance(req, ShapeRequest) and req.operator == "graph"  # the shape itself, over the graph's neighbourhood
    out = describe_many(small_blob, ["isomap", "lesi"], cache=False)  # shape readers and spectra together
    np.testing.assert_array_equal(out["isomap"], describe(small_blob, "isomap", cache=False))
    with pytest.raises(SpecdescError, match="reads operator 'graph' only"):
        describe(small_blob, "isomap", operator="cotangent", cache=False)
    with pytest.raises(SpecdescError, match="n_landmarks=20 must exceed n_eigs=33"):
        describe(small_blob, "isomap", n_landmarks=20, cache=False)
    with pytest.raises(SpecdescError, match="700 landmarks asked \\(for 33 eigenvalues\\), the shape has 642 vertices"):
        describe(small_blob, "isomap", n_landmarks=700, cache=False)


def test_landmark_counts_of_one_shape_share_one_sampling_and_match_a_fresh_one():
    """The settings of a grid (50, 100, 200 landmarks) extend one farthest-point sampling per shape;
    each must equal what a fresh sampling gives, in either order of asking."""
    import scipy.sparse as sp
    from scipy.sparse.csgraph import dijkstra

    from specdesc.descriptors import isomap as iso

    m = blob(subdivisions=3, seed=4)
    fresh = {k: DESCRIPTORS.build("isomap", n_eigs=10, n_landmarks=k)(blob(subdivisions=3, seed=4))
             for k in (30, 60, 15)}
    shared = {k: DESCRIPTORS.build("isomap", n_eigs=10, n_landmarks=k)(m) for k in (30, 60, 15)}
    for k in fresh:
        np.testing.assert_array_equal(shared[k], fresh[k])
    assert len(iso._SAMPLERS[id(m)]) == 1 and len(next(iter(iso._SAMPLERS[id(m)].values())).chosen) == 60
    # the resumed sampling is farthest-point sampling: each landmark is the vertex farthest from the ones before
    G = iso.geodesic_graph(m, 10)
    chosen, rows = iso.farthest_point_geodesics(G, m.verts, 12)
    assert sp.issparse(G) and len(set(chosen.tolist())) == 12
    for i in range(1, 12):
        d = dijkstra(G, directed=False, indices=chosen[:i]).min(axis=0)
        assert d[chosen[i]] == pytest.approx(d.max())
    np.testing.assert_allclose(rows, dijkstra(G, directed=False, indices=chosen))
    key = id(m)
    del m, shared
    import gc

    gc.collect()
    assert key not in iso._SAMPLERS  # a shape's sampling goes with the shape
