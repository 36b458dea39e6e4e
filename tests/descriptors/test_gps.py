import numpy as np
import pytest

import specdesc
from specdesc import describe
from specdesc.descriptors.gps import gps_embedding
from specdesc.mesh.shapes import blob


def test_embedding_is_scaled_eigenvectors():
    m = blob(3, seed=51)
    s = specdesc.compute_spectrum(m, "cotangent", k=6, vectors=True, cache=False)
    X = gps_embedding(s.nonzero(5), s.nonzero_vectors(5))
    np.testing.assert_allclose(X * np.sqrt(s.evals[1:6]), s.evecs[:, 1:6], rtol=1e-12)
    # mass-weighted centre at the origin (phi_i are B-orthogonal to the constant zero mode)
    np.testing.assert_allclose(s.mass @ X, 0, atol=1e-8 * np.abs(X).max() * s.mass.sum())


def test_histograms_sum_to_one_and_have_the_stated_size():
    x = describe(blob(3, seed=52), "gps", n_shells=3, n_bins=10, cache=False)
    assert x.shape == (3 * 4 // 2 * 10,)
    assert x.sum() == pytest.approx(1.0) and (x >= 0).all()


def test_scale_invariant_and_seed_dependent():
    m = blob(3, seed=53)
    a = describe(m, "gps", cache=False)
    np.testing.assert_allclose(describe(m.with_verts(m.verts * 3.0), "gps", cache=False), a, atol=1e-9)
    assert not np.array_equal(describe(m, "gps", seed=1, cache=False), a)


def test_different_shapes_differ():
    a = describe(blob(3, seed=54), "gps", cache=False)
    b = describe(blob(3, seed=55, amplitude=0.5), "gps", cache=False)
    assert np.abs(a - b).sum() > 0.05


def test_vertex_sampling_ignores_the_masses_and_area_sampling_follows_them():
    import dataclasses

    from specdesc import build_descriptor, compute_spectrum

    m = blob(3, seed=56)
    spec = compute_spectrum(m, "cotangent", k=16, vectors=True, cache=False)
    rng = np.random.default_rng(0)
    skewed = dataclasses.replace(spec, mass=spec.mass * rng.uniform(0.05, 20.0, spec.mass.shape))
    vertex, area = build_descriptor("gps", sampling="vertex"), build_descriptor("gps")
    np.testing.assert_array_equal(vertex.compute(skewed), vertex.compute(spec))
    assert np.abs(area.compute(skewed) - area.compute(spec)).sum() > 0.05
    assert np.abs(vertex.compute(spec) - area.compute(spec)).sum() > 0
    with pytest.raises(specdesc.SpecdescError, match="sampling must be one of area, vertex"):
        build_descriptor("gps", sampling="uniform").request()
