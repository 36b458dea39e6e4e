"""Shape-DNA and its normalized variants: LaPy agreement, scaling laws, degenerate input."""

import numpy as np
import pytest

from specdesc import build_descriptor
from scipy.sparse.linalg import eigsh

import specdesc
from specdesc import SpecdescError, describe
from specdesc.descriptors.shapedna import normalize_evals
from specdesc.mesh.shapes import blob, icosphere, torus


@pytest.mark.data
def test_barycentric_shapedna_equals_lapy_on_tosca(tosca_dir):
    lapy = pytest.importorskip("lapy")
    m = specdesc.read_mesh(tosca_dir / "centaur0.off")
    k = 34
    ev, _ = lapy.Solver(lapy.TriaMesh(np.asarray(m.verts), np.asarray(m.triangles)), lump=True).eigs(k=k)
    x = describe(m, "shapedna", n_eigs=k - 1, normalize="none", operator_params={"mass": "barycentric"}, cache=False)
    np.testing.assert_allclose(x, ev[1:], rtol=1e-6)


def test_barycentric_spectrum_equals_lapy_on_generated_mesh():
    lapy = pytest.importorskip("lapy")
    m = blob(4, seed=31)
    ev, _ = lapy.Solver(lapy.TriaMesh(np.asarray(m.verts), np.asarray(m.triangles)), lump=True).eigs(k=20)
    s = specdesc.compute_spectrum(m, "cotangent", k=20, mass="barycentric", cache=False)
    np.testing.assert_allclose(s.evals[1:], ev[1:], rtol=1e-8)


def test_scaling_laws():
    m = blob(3, seed=32)
    s = 2.5
    big = m.with_verts(m.verts * s)
    raw, raw_big = describe(m, "shapedna", cache=False), describe(big, "shapedna", cache=False)
    np.testing.assert_allclose(raw_big, raw / s**2, rtol=1e-9)
    for name, params in [("shapedna_normalized", {}), ("shapedna", {"normalize": "first"}),
                         ("shapedna", {"normalize": "area"}), ("shapedna", {"normalize": "volume"}),
                         ("cshapedna", {})]:
        np.testing.assert_allclose(describe(big, name, cache=False, **params),
                                   describe(m, name, cache=False, **params), rtol=1e-8, err_msg=f"{name} {params}")
    np.testing.assert_allclose(describe(big, "shapedna", normalize="reweight", cache=False),
                               describe(m, "shapedna", normalize="reweight", cache=False) / s**2, rtol=1e-9)


def test_normalizations_by_hand():
    lam = np.array([2.0, 4.0, 9.0])
    np.testing.assert_allclose(normalize_evals(lam, "first"), [1.0, 2.0, 4.5])
    np.testing.assert_allclose(normalize_evals(lam, "area", area=3.0), [6.0, 12.0, 27.0])
    np.testing.assert_allclose(normalize_evals(lam, "volume", volume=8.0), [8.0, 16.0, 36.0])
    np.testing.assert_allclose(normalize_evals(lam, "reweight"), [2.0, 2.0, 3.0])
    with pytest.raises(SpecdescError, match="closed mesh"):
        normalize_evals(lam, "volume", volume=float("nan"))


def test_normalized_variant_equals_first_normalization():
    m = blob(3, seed=33)
    np.testing.assert_allclose(describe(m, "shapedna_normalized", cache=False),
                               describe(m, "shapedna", normalize="first", n_eigs=10, cache=False), rtol=1e-12)
    np.testing.assert_allclose(describe(m, build_descriptor("shapedna_normalized", setting="paper"), cache=False),
                               describe(m, "shapedna", normalize="first", cache=False), rtol=1e-12)


def test_area_normalized_sphere_is_weyl_like():
    """Unit-area sphere: l(l+1) * 4 pi / (4 pi r^2) with r = 1, times area 4 pi -> 4 pi l(l+1)."""
    x = describe(icosphere(5), "shapedna", normalize="area", n_eigs=8, cache=False)
    np.testing.assert_allclose(x, 4 * np.pi * np.array([2, 2, 2, 6, 6, 6, 6, 6]), rtol=3e-3)


def test_volume_normalization_needs_closed_mesh():
    open_mesh = torus(8, 6).select_faces(np.arange(96) >= 4)
    with pytest.raises(SpecdescError, match="closed mesh"):
        describe(open_mesh, "shapedna", normalize="volume", n_eigs=5, cache=False)


@pytest.mark.data
def test_shrec_351_zero_area_faces_cleaned_not_crashing(shrec_dir):
    """SHREC'07 351.off has 5 zero-area faces: a plain cotangent solve fails on it."""
    import igl

    m = specdesc.read_mesh(shrec_dir / "351.off")
    A = -igl.cotmatrix(m.verts, m.triangles)
    B = igl.massmatrix(m.verts, m.triangles, igl.MASSMATRIX_TYPE_VORONOI)
    with pytest.raises(RuntimeError, match="Factor is exactly singular"):
        eigsh(A, k=10, M=B, sigma=-0.01)
    s = specdesc.compute_spectrum(m, "cotangent", k=34, cache=False)
    assert s.cleaning["zero_area_faces"] == 5
    x = describe(m, "shapedna", cache=False)
    assert np.isfinite(x).all() and (x > 0).all()
