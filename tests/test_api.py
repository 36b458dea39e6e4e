import numpy as np
import pytest

import specdesc
from specdesc import SpecdescError, describe, describe_many
from specdesc.mesh.shapes import blob
from specdesc.spectrum import compute as compute_mod


def test_descriptors_sharing_an_operator_share_one_solve(monkeypatch):
    calls = []
    real = compute_mod.eigensolve

    def wrapped(A, B, k, **kw):
        calls.append((A.shape[0], k, kw.get("vectors")))
        return real(A, B, k, **kw)

    monkeypatch.setattr(compute_mod, "eigensolve", wrapped)
    m = blob(3, seed=71)
    names = ["shapedna", "shapedna_normalized", "cshapedna", "gps", "lesi"]
    out = describe_many(m, names, cache=False)
    assert list(out) == names
    # one cotangent solve sized for cshapedna (66 + 1) with gps's 15 vectors (+ the zero mode),
    # one graph solve without vectors
    assert sorted(calls) == sorted([(m.n_verts, 67, 16), (m.n_verts, 34, 0)])
    for name in names:  # and each equals the descriptor computed alone
        np.testing.assert_allclose(out[name], describe(m, name, cache=False), rtol=1e-9, atol=1e-12)


def test_different_operator_parameters_do_not_share(monkeypatch):
    calls = []
    real = compute_mod.eigensolve
    monkeypatch.setattr(compute_mod, "eigensolve", lambda A, B, k, **kw: calls.append(k) or real(A, B, k, **kw))
    barycentric = specdesc.build_descriptor("shapedna", operator_params={"mass": "barycentric"})
    describe_many(blob(2, seed=72), {"v": "shapedna", "b": barycentric},
                  cache=False)
    assert len(calls) == 2


def test_describe_accepts_paths_and_repeated_names(tmp_path):
    m = blob(2, seed=73)
    p = specdesc.write_mesh(m, tmp_path / "m.ply")
    np.testing.assert_allclose(describe(p, "lesi", cache=False), describe(m, "lesi", cache=False), rtol=1e-9)
    out = describe_many(m, ["lesi", specdesc.build_descriptor("lesi", normalize=False)], cache=False)
    assert list(out) == ["lesi", "lesi#2"]


def test_spectrum_record():
    m = blob(3, seed=74)
    s = specdesc.compute_spectrum(m, "graph", k=10, vectors=True, cache=False)
    assert s.k == 10 and s.n_components == 1 and s.evecs.shape == (m.n_verts, 10)
    assert s.n_verts == m.n_verts and s.area == pytest.approx(m.area) and s.volume == pytest.approx(m.volume())
    from specdesc.operators import get_operator

    np.testing.assert_allclose(s.mass, get_operator("graph")(m)[1].diagonal(), rtol=1e-14)  # the degrees
    with pytest.raises(SpecdescError, match="holds 9 nonzero"):
        s.nonzero(12)
    with pytest.raises(SpecdescError, match="exactly one"):
        specdesc.compute_spectrum(m, "graph", k=3, n_nonzero=3)
    with pytest.raises(SpecdescError, match="expected a Mesh"):
        describe(42, "lesi")


def test_the_operator_axis_reads_the_named_laplacian():
    """Shape-DNA on the robust Laplacian and LESI's normalization on the cotangent spectrum, against
    dense solves of the matrices made directly by robust-laplacian and libigl."""
    import igl
    import robust_laplacian
    import scipy.linalg as sla

    m = blob(3, seed=75)
    L, M = robust_laplacian.mesh_laplacian(m.verts, m.triangles)
    ref = sla.eigh(L.toarray(), M.toarray(), eigvals_only=True)[1:34]
    np.testing.assert_allclose(describe(m, "shapedna", normalize="none", operator="robust", cache=False), ref, rtol=1e-8)
    C = -igl.cotmatrix(m.verts, m.triangles)
    B = igl.massmatrix(m.verts, m.triangles, igl.MASSMATRIX_TYPE_VORONOI)
    lam = sla.eigh(C.toarray(), B.toarray(), eigvals_only=True)[1:34]
    np.testing.assert_allclose(describe(m, "lesi", operator="cotangent", cache=False),
                               np.log(lam) - np.log(lam[0]), atol=1e-8)
    assert not np.allclose(describe(m, "lesi", cache=False), np.log(lam) - np.log(lam[0]), atol=1e-3)


def test_pointwise_signatures_are_public_and_made_global_by_one_step():
    """specdesc.signature gives the (n_verts, n_values) matrix; the descriptor is its mass-weighted summary."""
    import numpy as np

    import specdesc
    from specdesc.descriptors.kernels import surface_summary
    from specdesc.mesh.shapes import blob

    m = blob(3, seed=1)
    for name, n_values, mean in (("hks", 8, False), ("wks", 8, False), ("sihks", 3, True)):
        h = specdesc.signature(m, name, cache=False)
        assert h.shape == (m.n_verts, n_values) and np.isfinite(h).all()
        spec = specdesc.compute_spectrum(m, "cotangent", n_nonzero=100, vectors=100, cache=False)
        d = specdesc.build_descriptor(name)
        np.testing.assert_allclose(surface_summary(h, spec.mass, d.quantiles, mean=mean),
                                   specdesc.describe(m, name, cache=False), rtol=1e-12)
    loose = specdesc.Mesh(np.vstack([m.verts, [[5.0, 5.0, 5.0]]]), m.faces)  # an isolated vertex, cleaned away
    h = specdesc.signature(loose, "hks", n_times=3, cache=False)
    assert h.shape == (m.n_verts + 1, 3) and np.isnan(h[-1]).all() and np.isfinite(h[:-1]).all()
    with pytest.raises(specdesc.SpecdescError, match="lesi is a global descriptor, not a pointwise signature"):
        specdesc.signature(m, "lesi")
