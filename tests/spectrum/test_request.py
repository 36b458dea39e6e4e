"""Spectrum requests: checked by the operator, grouped into one solve per (operator, parameters)."""

import numpy as np
import pytest

from specdesc import SpecdescError, SpectrumRequest, describe
from specdesc.pipeline import compute_features
from specdesc.datasets import Synthetic
from specdesc.datasets.synthetic import tube_mesh
from specdesc.mesh.shapes import blob
from specdesc.spectrum import solve_requests


def test_make_fills_the_operators_defaults_and_checks_them():
    r = SpectrumRequest.make("cotangent", {}, n_nonzero=10)
    assert r.operator_params == {"mass": "voronoi"} and r.n_vectors == 0
    assert SpectrumRequest.make("cotangent", {"mass": None}, n_nonzero=10) == r  # None: the default
    assert SpectrumRequest.make("cotangent", {"mass": "voronoi"}, n_nonzero=10).group == r.group
    assert SpectrumRequest.make("cotangent", {"mass": "barycentric"}, n_nonzero=10).group != r.group
    assert SpectrumRequest.make("graph", {"mass": None}, n_nonzero=3).operator_params == {
        "t": None, "t_rule": "dmax", "alpha": 0.0, "n_neighbors": 10}  # every kind's parameters; a mesh's solve reads its own
    with pytest.raises(SpecdescError, match="operator 'graph' has no parameter mass"):
        SpectrumRequest.make("graph", {"mass": "voronoi"}, n_nonzero=3)
    for bad in ({"n_nonzero": 0}, {"n_nonzero": 2.0}, {"n_nonzero": 3, "n_vectors": 4}, {"n_nonzero": True}):
        with pytest.raises(SpecdescError, match="spectrum request"):
            SpectrumRequest.make("graph", **bad)
    assert str(SpectrumRequest.make("cotangent", n_nonzero=5, n_vectors=2)) == \
        "cotangent(mass='voronoi'): 5 eigenvalues, 2 eigenvectors"


def test_one_solve_per_group_sized_for_the_largest_need(solves):
    m = blob(3, seed=91)
    reqs = [SpectrumRequest.make("cotangent", n_nonzero=10), SpectrumRequest.make("graph", n_nonzero=4),
            SpectrumRequest.make("cotangent", {"mass": "voronoi"}, n_nonzero=20, n_vectors=3),
            SpectrumRequest.make("cotangent", {"mass": "barycentric"}, n_nonzero=5)]
    spectra = solve_requests(m, reqs, cache=False)
    assert sorted(solves) == sorted([(21, 4), (5, 0), (6, 0)])
    assert spectra[0] is spectra[2] and spectra[0].n_nonzero == 20 and spectra[0].n_vectors == 4
    assert spectra[1].operator == "graph" and spectra[3].params == {"mass": "barycentric"}


def test_errors_return_puts_the_exception_in_place():
    tiny = blob(0, seed=1).renamed("tiny")  # 12 vertices
    out = solve_requests(tiny, [SpectrumRequest.make("graph", n_nonzero=3),
                                SpectrumRequest.make("cotangent", n_nonzero=30)], cache=False, errors="return")
    assert out[0].n_nonzero == 3 and isinstance(out[1], SpecdescError) and "12 vertices" in str(out[1])
    with pytest.raises(SpecdescError, match="12 vertices"):
        solve_requests(tiny, [SpectrumRequest.make("cotangent", n_nonzero=30)], cache=False)


def small_tube():
    return tube_mesh("capsule", 6.0, bend=0.5, bend_phase=0.0, scale=1.0, n_rings=6, n_segments=9, name="tube56")


def test_prefetch_never_makes_a_shape_fail_that_the_request_alone_can_serve(solves):
    """The reliability trial's finding: a 56-vertex mesh failed shapedna in `run.py` because the
    default prefetch asked for cShape-DNA's 66 eigenvalues."""
    m = small_tube()
    assert m.n_verts == 56
    own = SpectrumRequest.make("cotangent", n_nonzero=33)
    big = SpectrumRequest.make("cotangent", n_nonzero=66, n_vectors=15)
    (spec,) = solve_requests(m, [own], cache=False, prefetch=[big])
    assert spec.n_nonzero == 33
    alone = describe(m, "shapedna", normalize="none", cache=False)
    np.testing.assert_array_equal(spec.nonzero(33), alone)


def test_prefetch_does_not_change_features_where_it_fits(tmp_path):
    ds = Synthetic(n_classes=2, per_class=2)
    a = compute_features(ds, ["shapedna", "lesi"], cache=False)
    b = compute_features(ds, ["shapedna", "lesi"], cache=tmp_path, prefetch=["cshapedna", "gps"])
    for k in a:
        np.testing.assert_allclose(b[k].X, a[k].X, rtol=1e-10)


def test_a_shared_solve_never_fails_a_request_that_could_be_served_alone():
    """Issue 22, finding 3: Shape-DNA (33) beside cShape-DNA (66) on a 42-vertex mesh was failed with
    cShape-DNA's 'asked for 66'; each request now gets the first solve that covers it, or its own error."""
    from specdesc.mesh.shapes import icosphere
    from specdesc.spectrum.request import SpectrumRequest as R

    m = icosphere(1)  # 42 vertices
    reqs = [R.make("cotangent", n_nonzero=33), R.make("cotangent", n_nonzero=66), R.make("cotangent", n_nonzero=20, n_vectors=20)]
    got = solve_requests(m, reqs, cache=False, errors="return")
    assert got[0].n_nonzero == 33 and got[2].n_vectors == 21  # served by the solves of their own size
    assert isinstance(got[1], SpecdescError) and "asked for 66 nonzero eigenvalues" in str(got[1])
    alone = solve_requests(m, reqs[:1], cache=False)[0]
    np.testing.assert_allclose(got[0].evals, alone.evals, rtol=1e-12)
    # the notebook API names the descriptor that cannot be described, and serves the one that can alone
    with pytest.raises(SpecdescError, match="cshapedna: asked for 66 nonzero eigenvalues"):
        from specdesc import describe_many

        describe_many(m, ["shapedna", "cshapedna"], cache=False)
    assert describe(m, "shapedna", cache=False).shape == (33,)
    # and a dataset run: Shape-DNA and GPS described on the small shape, cShape-DNA failed there alone
    from specdesc.datasets.base import Dataset, ShapeRecord

    class Tiny(Dataset):
        name = "tiny"

        def __init__(self):
            super().__init__()
            self._records = [ShapeRecord("ico1", "a")]

        def load(self, record):
            return m

    out = compute_features(Tiny(), ["shapedna", "cshapedna", "gps"], cache=False, prefetch=["hks"])
    assert out["shapedna"].n_shapes == 1 and out["gps"].n_shapes == 1
    assert out["cshapedna"].n_failed == 1 and "66" in out["cshapedna"].failures[0].error
