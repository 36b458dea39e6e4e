"""Point clouds: the PointCloud, its cleaning, reading and writing, and sampling a mesh."""

import numpy as np
import pytest

import specdesc
from specdesc import Mesh, PointCloud, SpecdescError, clean_points, read_mesh, read_shape, sample_points
from specdesc.mesh.io import write_points
from specdesc.mesh.shapes import icosphere


def box(lx=10.0, ly=1.0, lz=1.0) -> Mesh:
    """A closed axis-aligned box [0, lx] x [0, ly] x [0, lz] of 12 triangles."""
    v = np.array([[x, y, z] for x in (0, lx) for y in (0, ly) for z in (0, lz)], dtype=float)
    quads = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
    return Mesh(v, [[q[0], q[1], q[2]] for q in quads] + [[q[0], q[2], q[3]] for q in quads], name="box")


def test_point_cloud_is_immutable_and_checked():
    pc = PointCloud(np.random.default_rng(0).random((20, 3)), name="c.xyz")
    assert pc.kind == "pointcloud" and Mesh.kind == "mesh" and pc.n_points == 20 and pc.normals is None
    with pytest.raises(ValueError):
        pc.points[0, 0] = 1.0
    with pytest.raises(SpecdescError, match=r"c\.xyz: 1 points have NaN or infinite coordinates \(first: point 3"):
        PointCloud(np.r_[np.zeros((3, 3)), [[0, np.nan, 0]]], name="c.xyz")
    with pytest.raises(SpecdescError, match="shape \\(n_points, 3\\)"):
        PointCloud(np.zeros((4, 2)))
    with pytest.raises(SpecdescError, match="3 normals for 4 points"):
        PointCloud(np.zeros((4, 3)), np.zeros((3, 3)))
    with pytest.raises(SpecdescError, match="no points"):
        PointCloud(np.zeros((0, 3)))
    # a cloud and a mesh on the same points never share a cache key
    m = icosphere(1)
    assert PointCloud(m.verts).fingerprint() != m.fingerprint()


def test_cleaning_merges_exact_duplicates_and_counts_them():
    rng = np.random.default_rng(1)
    p = rng.random((30, 3))
    n = rng.normal(size=(30, 3))
    pc = PointCloud(np.r_[p, p[:4]], np.r_[n, -n[:4]], name="dups")
    out, rep = clean_points(pc)
    assert rep.kind == "pointcloud" and rep.duplicate_points == 4 and rep.n_verts_in == 34 and rep.n_verts == 30
    np.testing.assert_array_equal(out.points, p)
    np.testing.assert_array_equal(out.normals, n)  # the first of each position keeps its normal
    assert "merged 4 duplicate points" in str(rep)
    np.testing.assert_array_equal(rep.vertex_map, np.r_[np.arange(30), np.arange(4)])
    same, rep2 = clean_points(out)
    assert same is out and not rep2.changed


@pytest.mark.parametrize("ext", [".xyz", ".ply", ".off"])
def test_points_round_trip_through_each_writable_format(tmp_path, ext):
    rng = np.random.default_rng(2)
    pc = PointCloud(rng.random((50, 3)), rng.normal(size=(50, 3)), name="pc")
    back = read_shape(write_points(pc, tmp_path / f"pc{ext}"))
    assert isinstance(back, PointCloud)
    np.testing.assert_allclose(back.points, pc.points, rtol=1e-15)
    np.testing.assert_allclose(back.normals, pc.normals, rtol=1e-15)
    with pytest.raises(SpecdescError, match=r"read_shape reads it"):
        read_mesh(tmp_path / f"pc{ext}")


def test_readers_of_the_text_point_formats(tmp_path):
    p = np.random.default_rng(3).random((12, 3))
    (tmp_path / "a.pts").write_text("12\n" + "".join(f"{x} {y} {z} 0.5 10 20 30\n" for x, y, z in p))
    (tmp_path / "b.txt").write_text("// x, y, z\n" + "".join(f"{x},{y},{z}\n" for x, y, z in p))
    (tmp_path / "c.obj").write_text("".join(f"v {x} {y} {z}\n" for x, y, z in p) + "vn 0 0 1\n" * 12)
    for name in ("a.pts", "b.txt", "c.obj"):
        got = read_shape(tmp_path / name)
        assert isinstance(got, PointCloud), name
        np.testing.assert_allclose(got.points, p, rtol=1e-15)
    assert read_shape(tmp_path / "a.pts").normals is None  # intensity and colour are not normals
    np.testing.assert_array_equal(read_shape(tmp_path / "c.obj").normals, np.tile([0.0, 0.0, 1.0], (12, 1)))
    assert isinstance(read_shape(specdesc.write_mesh(icosphere(1), tmp_path / "m.off")), Mesh)


def test_uniform_samples_are_seeded_and_spread_by_area():
    m = box()
    a, b, c = (sample_points(m, 20000, seed=s) for s in (7, 7, 8))
    assert a == b and not np.array_equal(a.points, c.points) and a.n_points == 20000
    x = a.points
    on_cap = np.isclose(x[:, 0], 0.0, atol=1e-9) | np.isclose(x[:, 0], 10.0, atol=1e-9)
    # the two 1 x 1 caps hold 2 of the 42 units of area: 952 of 20000 points expected, sd 30
    assert abs(on_cap.sum() - 20000 * 2 / 42) < 5 * np.sqrt(20000 * (2 / 42) * (40 / 42))
    for axis, lim in ((1, 1.0), (2, 1.0)):  # each long side holds 10 of 42
        side = np.isclose(x[:, axis], 0.0, atol=1e-9) & ~on_cap
        assert abs(side.sum() - 20000 * 10 / 42) < 5 * np.sqrt(20000 * (10 / 42) * (32 / 42))
    # every sample lies on the surface, its normal the face's
    d = np.minimum.reduce([x[:, 0], 10 - x[:, 0], x[:, 1], 1 - x[:, 1], x[:, 2], 1 - x[:, 2]])
    assert np.abs(d).max() < 1e-12 and (x >= -1e-12).all()
    np.testing.assert_allclose(np.linalg.norm(a.normals, axis=1), 1.0)


def test_poisson_samples_are_seeded_exact_in_number_and_spaced():
    m = icosphere(4)
    a, b = sample_points(m, 2000, seed=3, method="poisson"), sample_points(m, 2000, seed=3, method="poisson")
    assert a == b and a.n_points == 2000
    from scipy.spatial import cKDTree

    def min_gap(pc):
        d, _ = cKDTree(pc.points).query(pc.points, 2)
        return d[:, 1].min()

    uniform = sample_points(m, 2000, seed=3)
    # measured: 0.061 for Poisson, 0.001 for uniform samples, the disk radius guess being 0.066
    assert min_gap(a) > 30 * min_gap(uniform) and min_gap(a) > 0.05


def test_vertex_samples_are_the_mesh_vertices():
    m = icosphere(3)
    pc = sample_points(m, method="vertices")
    np.testing.assert_array_equal(pc.points, m.verts)
    np.testing.assert_allclose(np.einsum("ij,ij->i", pc.normals, m.verts), 1.0, atol=1e-2)  # outward, radial
    sub = sample_points(m, 100, seed=1, method="vertices")
    assert sub.n_points == 100 and set(map(tuple, sub.points)) <= set(map(tuple, m.verts))
    with pytest.raises(SpecdescError, match="asked for 700 of the mesh's vertices, it has 642"):
        sample_points(m, 700, method="vertices")
    with pytest.raises(SpecdescError, match="unknown sampling method 'grid'"):
        sample_points(m, 10, method="grid")


def test_a_sampled_cloud_is_named_for_what_it_is(tmp_path):
    m = icosphere(2).renamed("sphere.off")
    assert sample_points(m, 100, seed=0).name == "sphere.off (100 uniform samples)"
    assert sample_points(m, method="vertices").name == "sphere.off (162 vertices)"
    with pytest.raises(SpecdescError, match=r"sphere.off \(100 uniform samples\): the cotangent operator needs a mesh"):
        specdesc.describe(sample_points(m, 100, seed=0), "shapedna", cache=False)
    with pytest.raises(SpecdescError, match="the folder .*missing does not exist"):
        write_points(sample_points(m, 10), tmp_path / "missing" / "c.xyz")
    with pytest.raises(SpecdescError, match="the folder .*missing does not exist"):
        specdesc.write_mesh(m, tmp_path / "missing" / "m.off")


def test_sampling_a_point_cloud_takes_a_subset_of_its_points():
    """Issue 22, finding 10: sample_points(point_cloud, 50) raised AttributeError."""
    cloud = sample_points(icosphere(3), 500, seed=0)
    sub = sample_points(cloud, 50, seed=1)
    assert sub.n_points == 50 and set(map(tuple, sub.points)) <= set(map(tuple, cloud.points))
    assert sample_points(cloud, 5000) is cloud and sample_points(cloud, method="vertices") is cloud
    np.testing.assert_array_equal(sample_points(cloud, 50, seed=1).points, sub.points)  # seeded
    with pytest.raises(SpecdescError, match="Poisson-disk sampling needs a mesh's surface"):
        sample_points(cloud, 50, method="poisson")
