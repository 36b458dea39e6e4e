import numpy as np
import pytest

from specdesc import SpecdescError
from specdesc.datasets import Synthetic
from specdesc.mesh.shapes import blob, icosphere
from specdesc.datasets import PerturbedDataset
from specdesc.perturbations import PERTURBATIONS, perturb, shape_seed
from specdesc.perturbations.noise import vertex_normals


def test_registry():
    assert {"noise", "scale", "downsample"} <= set(PERTURBATIONS.names())
    with pytest.raises(SpecdescError, match="no parameter"):
        perturb(icosphere(1), "noise", sigma=1)


def test_vertex_normals_on_a_sphere_are_radial():
    m = icosphere(3)
    n = vertex_normals(m)
    np.testing.assert_allclose(np.einsum("ij,ij->i", n, m.verts), 1.0, atol=2e-3)


@pytest.mark.parametrize("level", [0.005, 0.01, 0.02])
def test_noise_moves_along_normals_within_bound_and_keeps_connectivity(level):
    m = blob(3, seed=81)
    out = perturb(m, "noise", level=level, seed=4)
    assert np.array_equal(out.face_data, m.face_data) and np.array_equal(out.face_offsets, m.face_offsets)
    d = out.verts - m.verts
    n = vertex_normals(m)
    along = np.einsum("ij,ij->i", d, n)
    np.testing.assert_allclose(d, along[:, None] * n, atol=1e-12)  # purely along the normal
    assert np.abs(along).max() <= level * m.bbox_diagonal
    assert np.abs(along).max() > 0.9 * level * m.bbox_diagonal  # and it uses the range
    assert np.array_equal(perturb(m, "noise", level=level, seed=4).verts, out.verts)  # seeded
    assert not np.array_equal(perturb(m, "noise", level=level, seed=5).verts, out.verts)


def test_scale_multiplies_the_bounding_box_by_a_factor_from_the_set():
    m = blob(2, seed=82)
    ext = m.verts.max(0) - m.verts.min(0)
    seen = set()
    for seed in range(40):
        out = perturb(m, "scale", seed=seed)
        f = (out.verts.max(0) - out.verts.min(0)) / ext
        np.testing.assert_allclose(f, f[0], rtol=1e-12)
        assert any(abs(f[0] - s) < 1e-12 for s in (0.5, 0.875, 1.25, 1.625, 2.0))
        seen.add(round(float(f[0]), 6))
    assert len(seen) == 5
    out = perturb(m, "scale", factors=[3.0], seed=0)
    np.testing.assert_allclose(out.verts.max(0) - out.verts.min(0), 3 * ext, rtol=1e-12)


@pytest.mark.parametrize("fraction", [0.2, 0.5])
def test_downsample_hits_its_target_and_keeps_topology(fraction):
    m = blob(5, seed=83)  # 10,242 vertices, closed, genus 0
    out = perturb(m, "downsample", fraction=fraction)
    assert abs(out.n_verts / (fraction * m.n_verts) - 1) <= 0.05
    assert out.components()[0] == 1 and out.is_closed()
    euler = out.n_verts - len(out.edges) + out.n_faces
    assert euler == 2  # still a sphere


def test_downsample_check_fails_loudly():
    with pytest.raises(SpecdescError, match="off the target"):
        perturb(blob(3, seed=84), "downsample", fraction=0.01, tolerance=0.01)


def test_perturbed_dataset_seeds_per_shape_and_caches(tmp_path, monkeypatch):
    base = Synthetic(n_classes=1, per_class=3)
    pds = PerturbedDataset(base, "scale", seed=7, cache=tmp_path, keep=True)
    recs = base.records()
    meshes = [pds.load(r) for r in recs]
    ratios = [m.bbox_diagonal / base.load(r).bbox_diagonal for m, r in zip(meshes, recs)]
    expected = [float(np.random.default_rng(shape_seed(7, r.name)).choice([0.5, 0.875, 1.25, 1.625, 2.0])) for r in recs]
    np.testing.assert_allclose(ratios, expected, rtol=1e-12)
    assert len(list(tmp_path.rglob("*.npz"))) == 3
    import specdesc.datasets.transformed as dmod

    monkeypatch.setattr(dmod, "perturb", lambda *a, **k: (_ for _ in ()).throw(AssertionError("recomputed")))
    again = [pds.load(r) for r in recs]  # from the cache
    assert all(a == b for a, b in zip(again, meshes))
