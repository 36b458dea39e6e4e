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
    with pytest.raises(specdesc.SpecdescError, match="sampling must be one of .area., .vertex."):
        build_descriptor("gps", sampling="uniform").request()


def test_histograms_match_a_pair_by_pair_count():
    """Every pair of sampled vertices, counted one at a time into (shell pair, distance bin), as the
    docstring defines it: the shell-by-shell blocks must give the same counts."""
    from specdesc import build_descriptor, compute_spectrum

    spec = compute_spectrum(blob(3, seed=57), "cotangent", k=8, vectors=True, cache=False)
    ns, nb, n = 3, 5, 60
    x = build_descriptor("gps", n_eigs=6, n_shells=ns, n_bins=nb, n_samples=n, seed=4).compute(spec)
    X = gps_embedding(spec.nonzero(6), spec.nonzero_vectors(6))
    r = np.linalg.norm(X, axis=1)
    order = np.argsort(r, kind="stable")
    w = spec.mass[order]
    pick = order[np.random.default_rng(4).choice(len(order), size=n, replace=True, p=w / w.sum())]
    lo, hi = r.min(), r.max()
    counts = np.zeros((ns, ns, nb))
    for i in range(n):
        for j in range(i + 1, n):
            si, sj = (min(int((r[p] - lo) / (hi - lo) * ns), ns - 1) for p in (pick[i], pick[j]))
            d = np.linalg.norm(X[pick[i]] - X[pick[j]])
            counts[min(si, sj), max(si, sj), min(int(d / (2 * hi) * nb), nb - 1)] += 1
    expected = np.concatenate([counts[a, b] for a in range(ns) for b in range(a, ns)]) / (n * (n - 1) / 2)
    np.testing.assert_allclose(x, expected, atol=1e-12)
    assert (counts.sum(axis=2)[np.triu_indices(ns, 1)] > 0).any()  # pairs across shells were counted
