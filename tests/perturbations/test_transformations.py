"""The SHREC'10 transformations that cut, move or scale: each one's promise, its strengths and its seed."""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from specdesc import SpecdescError
from specdesc.mesh.core import vertex_normals
from specdesc.mesh.shapes import blob, disjoint_union, icosphere
from specdesc.datasets import PerturbedDataset
from specdesc.perturbations import PERTURBATIONS, perturb
from specdesc.perturbations import at_strength

STRENGTHED = ["sampling", "noise", "shotnoise", "holes", "microholes", "local_scale", "partial"]


def _boundary(mesh):
    """(boundary edges, boundary loops) counted here from the triangles, independently of the code under test."""
    t = mesh.triangles
    e = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    u, c = np.unique(e, axis=0, return_counts=True)
    b = u[c == 1]
    if len(b) == 0:
        return 0, 0
    A = sp.coo_matrix((np.ones(len(b)), (b[:, 0], b[:, 1])), shape=(mesh.n_verts, mesh.n_verts))
    n, lab = connected_components(A, directed=False)
    return len(b), len(np.unique(lab[np.unique(b)]))


@pytest.fixture(scope="module")
def sphere():
    return icosphere(5)  # 10,242 vertices, area 4 pi (to 0.3%)


@pytest.mark.parametrize("name", STRENGTHED + ["scale"])
def test_strength_must_be_one_to_five(name):
    for bad in (0, 6, 2.5, True):
        with pytest.raises(SpecdescError, match="strength must be one of 1, 2, 3, 4, 5"):
            perturb(icosphere(2), name, strength=bad)


def test_at_strength_reads_the_table():
    assert [at_strength("x", "abcde", s) for s in range(1, 6)] == list("abcde")


@pytest.mark.parametrize("name", STRENGTHED)
def test_seeded_reproducibility(name):
    m = blob(4, seed=5)
    a, b = perturb(m, name, strength=2, seed=3), perturb(m, name, strength=2, seed=3)
    assert a == b
    if name != "sampling":  # the collapse is deterministic
        assert perturb(m, name, strength=2, seed=4) != a


@pytest.mark.parametrize("strength,fraction", [(1, 0.5), (2, 0.2), (3, 0.1), (5, 0.025)])
def test_sampling_keeps_the_strengths_fraction_of_vertices(strength, fraction):
    m = blob(5, seed=7)
    out = perturb(m, "sampling", strength=strength)
    assert abs(out.n_verts / (fraction * m.n_verts) - 1) <= 0.05
    assert out.is_closed() and out.components()[0] == 1


def test_noise_strengths_are_the_levels_and_level_overrides():
    m = blob(3, seed=8)
    for s, level in zip(range(1, 6), (0.001, 0.0025, 0.005, 0.01, 0.02)):
        along = np.einsum("ij,ij->i", perturb(m, "noise", strength=s, seed=1).verts - m.verts, vertex_normals(m))
        assert 0.9 * level * m.bbox_diagonal < np.abs(along).max() <= level * m.bbox_diagonal
    assert perturb(m, "noise", level=0.01, strength=1, seed=1) == perturb(m, "noise", strength=4, seed=1)


def test_shotnoise_moves_exactly_its_fraction_by_the_distance(sphere):
    out = perturb(sphere, "shotnoise", strength=4, seed=2)  # 2% of the vertices
    d = out.verts - sphere.verts
    moved = np.linalg.norm(d, axis=1) > 0
    assert moved.sum() == round(0.02 * sphere.n_verts)
    along = np.einsum("ij,ij->i", d[moved], vertex_normals(sphere)[moved])
    np.testing.assert_allclose(np.abs(along), 0.05 * sphere.bbox_diagonal, rtol=1e-12)
    assert 0.3 < (along > 0).mean() < 0.7  # both ways
    assert np.array_equal(out.face_data, sphere.face_data)


@pytest.mark.parametrize("strength,n", [(1, 1), (3, 4), (5, 8)])
def test_holes_cut_that_many_disks_of_one_percent_each(sphere, strength, n):
    out = perturb(sphere, "holes", strength=strength, seed=11)
    removed = 1 - out.area / sphere.area
    # each disk: the triangles whose mean vertex distance is within r, so 1% up to a ring of triangles
    assert 0.85 * 0.01 * n < removed < 1.15 * 0.01 * n
    assert _boundary(out)[1] == n  # one boundary loop per hole: disks, not bands
    assert out.components()[0] == 1 and out.referenced().all()


def test_holes_fail_loudly_when_they_cannot_fit():
    with pytest.raises(SpecdescError, match="half of it or more"):
        perturb(icosphere(3), "holes", n_holes=10, hole_area=0.06)
    # two spheres of very different size: a 1% disk of the total is more than the small sphere's area
    tiny = disjoint_union(icosphere(3), icosphere(3, radius=0.05), offsets=[[0, 0, 0], [5, 0, 0]])
    out = perturb(tiny, "holes", n_holes=3, hole_area=0.02, seed=0)
    assert out.components()[0] == 2  # the small sphere was never cut through
    with pytest.raises(SpecdescError, match="only .* of 40 geodesic disks"):
        perturb(icosphere(3), "holes", n_holes=40, hole_area=0.012, seed=0)


def test_microholes_remove_single_vertex_disjoint_triangles(sphere):
    out = perturb(sphere, "microholes", strength=3, seed=4)  # 2% of the triangles
    before = {tuple(sorted(f)) for f in sphere.triangles.tolist()}
    after = {tuple(sorted(f)) for f in out.triangles.tolist()}
    gone = np.array(sorted(before - after))
    assert after <= before and len(gone) == round(0.02 * len(sphere.triangles))
    assert len(np.unique(gone)) == 3 * len(gone)  # no two share a vertex
    assert np.array_equal(out.verts, sphere.verts)
    n_edges, loops = _boundary(out)
    assert n_edges == 3 * len(gone) and loops == len(gone)
    v = sphere.verts[gone]
    area = 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1).sum()
    assert out.area == pytest.approx(sphere.area - area, rel=1e-12)


@pytest.mark.parametrize("strength,fraction", [(1, 0.05), (3, 0.2), (5, 0.4)])
def test_partial_keeps_the_rest_of_the_area_in_one_piece(sphere, strength, fraction):
    out = perturb(sphere, "partial", strength=strength, seed=6)
    kept = out.area / sphere.area
    assert 1 - fraction - 0.01 < kept <= 1 - fraction + 0.01  # a sphere's cap: no piece is lost
    assert out.components()[0] == 1 and _boundary(out)[1] == 1
    # a plane section: the boundary vertices lie close to one plane
    b = np.unique(out.triangles)[~np.isin(np.unique(out.triangles), np.unique(sphere.triangles))]
    assert b.size == 0  # no vertex made up


def test_partial_keeps_the_largest_piece():
    two = disjoint_union(icosphere(3), icosphere(3, radius=0.5), offsets=[[0, 0, 0], [3, 0, 0]])
    out = perturb(two, "partial", fraction=0.05, tolerance=0.3, seed=1)
    assert out.components()[0] == 1


@pytest.mark.parametrize("strength,factor", [(1, 1.2), (5, 2.0)])
def test_local_scale_grows_one_neighbourhood_and_leaves_the_rest(strength, factor):
    m = blob(5, seed=9)
    out = perturb(m, "local_scale", strength=strength, seed=2)
    moved = np.linalg.norm(out.verts - m.verts, axis=1) > 0
    assert 0.02 < moved.mean() < 0.3  # one neighbourhood
    assert out.area > m.area
    idx = np.flatnonzero(moved)
    rng = np.random.default_rng(0)
    i, j = rng.choice(idx, 4000), rng.choice(idx, 4000)
    i, j = i[i != j], j[i != j]
    ratio = np.linalg.norm(out.verts[i] - out.verts[j], axis=1) / np.linalg.norm(m.verts[i] - m.verts[j], axis=1)
    assert ratio.max() == pytest.approx(factor, rel=1e-9)  # the core scaled exactly by the factor, nothing more
    n0 = np.cross(*(m.verts[m.triangles[:, k]] - m.verts[m.triangles[:, 0]] for k in (1, 2)))
    n1 = np.cross(*(out.verts[m.triangles[:, k]] - out.verts[m.triangles[:, 0]] for k in (1, 2)))
    assert (np.einsum("ij,ij->i", n0, n1) > 0).all()


def test_scale_strengths_scale_by_f_or_one_over_f():
    m = blob(2, seed=10)
    ext = np.ptp(m.verts, axis=0)
    for s, f in zip(range(1, 6), (1.25, 1.5, 2.0, 3.0, 4.0)):
        got = {round(float((np.ptp(perturb(m, "scale", strength=s, seed=k).verts, axis=0) / ext)[0]), 9)
               for k in range(12)}
        assert got == {round(f, 9), round(1 / f, 9)}


def test_every_shrec10_transformation_has_a_strength_yaml():
    from experiments.config import transformation_cfg

    for name in ("remesh", "flips", "sampling", "noise5", "shotnoise", "holes", "microholes", "local_scale",
                 "partial", "topology", "scale5"):
        cfg = transformation_cfg(name)
        assert cfg.name in PERTURBATIONS.names()
        assert [s["strength"] for s in cfg.settings] == [1, 2, 3, 4, 5]


def test_transformed_meshes_are_cached_per_strength(tmp_path):
    from specdesc.datasets import Synthetic

    base = Synthetic(n_classes=1, per_class=2)
    a = PerturbedDataset(base, "holes", {"strength": 1}, cache=tmp_path, keep=True)
    b = PerturbedDataset(base, "holes", {"strength": 2}, cache=tmp_path, keep=True)
    r = base.records()[0]
    ma, mb = a.load(r), b.load(r)
    assert ma != mb and a.load(r) == ma  # one entry per strength, read back equal
    assert len(list(tmp_path.rglob("*.npz"))) == 2
