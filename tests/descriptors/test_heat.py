"""The heat-kernel family (heat trace, HKS, SI-HKS, WKS) against analytic spectra and identities."""

import numpy as np
import pytest

from specdesc import DESCRIPTORS, SpecdescError, compute_spectrum, describe
from specdesc.descriptors.hks import heat_kernel_signature
from specdesc.descriptors.kernels import scale_free_eigenvalues, scale_free_squares, weighted_quantiles
from specdesc.descriptors.wks import wave_kernel_signature
from specdesc.mesh.shapes import blob, icosphere

HEAT = ["heat_trace", "hks", "sihks", "wks"]


@pytest.fixture(scope="module")
def sphere5():
    return icosphere(5)  # 10,242 vertices


def test_heat_trace_of_the_sphere_is_the_analytic_one(sphere5):
    """Z(t) = sum_l (2l+1) exp(-t A l(l+1)), l = 1..9 (99 eigenvalues), A = 4 pi on the unit sphere.
    Measured: 1.4e-3 relative at t = 0.01, 5e-4 at t = 0.025, less later (the discrete eigenvalues
    are 0.7% low at l = 9, 4e-4 at l = 2, 2e-9 at l = 1)."""
    d = DESCRIPTORS.get("heat_trace")(n_eigs=99)
    z = describe(sphere5, d, cache=False)
    ls = np.arange(1, 10)
    A = sphere5.area
    want = np.array([np.sum((2 * ls + 1) * np.exp(-t * A * ls * (ls + 1))) for t in d.times()])
    np.testing.assert_allclose(z, want, rtol=2e-3)
    assert abs(A / (4 * np.pi) - 1) < 1e-3


def test_heat_trace_normalizations():
    s = compute_spectrum(blob(3, seed=2), "graph", n_nonzero=30, cache=False)
    t = np.geomspace(0.01, 1.0, 16)
    raw = np.exp(-np.outer(t, s.nonzero(30))).sum(axis=1)  # graph eigenvalues are not area-scaled
    for norm, div in (("none", 1.0), ("empty", s.n_verts), ("complete", 1 + (s.n_verts - 1) * np.exp(-t))):
        got = DESCRIPTORS.get("heat_trace")(n_eigs=30, normalization=norm, operator="graph")(s)
        np.testing.assert_allclose(got, raw / div, rtol=1e-13)


def test_hks_of_the_sphere_is_constant_over_the_surface(sphere5):
    """With whole eigenspaces (l = 1..3: 15 eigenpairs), sum_m Y_lm(x)^2 = (2l+1) / (4 pi) everywhere:
    measured spread (max - min) / mean 8e-5 at t = 0.01, 1e-5 at t = 0.2, over the 10,242 vertices."""
    s = compute_spectrum(sphere5, "cotangent", n_nonzero=15, vectors=True, cache=False)
    h = heat_kernel_signature(scale_free_eigenvalues(s, 15), scale_free_squares(s, 15), np.array([0.01, 0.05, 0.2]))
    spread = (h.max(axis=0) - h.min(axis=0)) / h.mean(axis=0)
    assert (spread < 5e-4).all(), spread
    x = DESCRIPTORS.get("hks")(n_eigs=15)(s).reshape(8, 5)
    np.testing.assert_allclose(x, x[:, :1] * np.ones((1, 5)), rtol=2e-3)  # every quantile the same


def test_hks_mean_is_the_heat_trace_and_wks_mean_is_one(small_blob):
    """Identities of the normalizations: sum_x m_x phi_i(x)^2 A = A, so the mass-weighted mean of
    HKS(., t) over the area is Z(t), and that of WKS(., e) is 1 at every energy."""
    s = compute_spectrum(small_blob, "cotangent", n_nonzero=40, vectors=True, cache=False)
    lam, phi2, m = scale_free_eigenvalues(s, 40), scale_free_squares(s, 40), s.mass
    t = np.geomspace(0.01, 1.0, 6)
    np.testing.assert_allclose(m @ heat_kernel_signature(lam, phi2, t) / m.sum(),
                               np.exp(-np.outer(t, lam)).sum(axis=1), rtol=1e-10)
    np.testing.assert_allclose(m @ wave_kernel_signature(lam, phi2, np.linspace(0, 9, 7), 0.4) / m.sum(), 1.0,
                               rtol=1e-10)


@pytest.mark.parametrize("name", HEAT)
def test_unchanged_when_the_mesh_is_scaled_by_3(name, small_blob):
    a = describe(small_blob, name, cache=False)
    b = describe(small_blob.with_verts(3.0 * small_blob.verts), name, cache=False)
    np.testing.assert_allclose(b, a, rtol=1e-6, atol=1e-9 * np.abs(a).max())


def test_sihks_is_the_fourier_magnitude_of_the_log_derivative(small_blob):
    """At one vertex, by hand: HKS at t = 2^tau, log, differences, |rfft|, the first n_freqs."""
    d = DESCRIPTORS.get("sihks")(n_eigs=30, tau_min=-7.0, tau_max=1.0, n_freqs=6)
    s = compute_spectrum(small_blob, "cotangent", n_nonzero=30, vectors=True, cache=False)
    lam, phi2 = scale_free_eigenvalues(s, 30), scale_free_squares(s, 30)
    taus = np.linspace(-7, 1, 33)
    x = 17
    h = np.array([np.sum(np.exp(-(2.0**tau) * lam) * phi2[x]) for tau in taus])
    want = np.abs(np.fft.rfft(np.diff(np.log(h))))[:6]
    from specdesc.descriptors.sihks import si_hks

    np.testing.assert_allclose(si_hks(lam, phi2, 2.0, taus, 6)[x], want, rtol=1e-12)
    assert d(s).shape == (36,)


def test_weighted_quantiles_by_hand():
    v = np.array([3.0, 1.0, 2.0, 4.0])
    # equal weights: mid-weight positions 1/8, 3/8, 5/8, 7/8 of sorted values 1, 2, 3, 4
    np.testing.assert_allclose(weighted_quantiles(v, np.ones(4), [0.125, 0.5, 0.875]).ravel(), [1.0, 2.5, 4.0])
    # the value 4 holds 3/4 of the weight: its mid-weight position is 5/8, the median lands at 1+ (0.5-3/16)/(7/16)*3
    got = weighted_quantiles(np.array([1.0, 4.0]), np.array([1.0, 3.0]), [0.5])
    np.testing.assert_allclose(got.ravel(), [1 + (0.5 - 0.125) / (0.625 - 0.125) * 3])
    np.testing.assert_allclose(weighted_quantiles(np.full(5, 7.0), np.arange(1.0, 6.0), [0.1, 0.9]).ravel(), 7.0)


@pytest.mark.parametrize("name,bad,match", [
    ("heat_trace", {"t_min": 1.0, "t_max": 0.5}, "needs 0 < t_min < t_max"),
    ("heat_trace", {"normalization": "full"}, "normalization must be one of 'none', 'empty', 'complete', got 'full'"),
    ("hks", {"quantiles": []}, "quantiles must be a non-empty list"),
    ("sihks", {"alpha": 1.0}, "alpha must be a number > 1"),
    ("sihks", {"n_freqs": 20}, "exceeds the 16 distinct Fourier terms"),
    ("wks", {"sigma": 0}, "sigma must be a positive number"),
])
def test_bad_parameters_fail_before_any_solve(name, bad, match, small_blob):
    with pytest.raises(SpecdescError, match=match):
        describe(small_blob, name, cache=False, **bad)
