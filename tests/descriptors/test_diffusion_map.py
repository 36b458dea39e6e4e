"""The diffusion map: LESI's operator at alpha = 0, a density-free one at alpha = 1."""

import numpy as np
import pytest

from specdesc import PointCloud, SpecdescError, compute_spectrum, describe
from specdesc.mesh.shapes import blob


def warped_sphere(n=3000, seed=0) -> PointCloud:
    """Points on the unit sphere with density proportional to 1 + 0.8 z (rejection sampling)."""
    rng = np.random.default_rng(seed)
    pts = []
    while len(pts) < n:
        x = rng.normal(size=(n, 3))
        x /= np.linalg.norm(x, axis=1)[:, None]
        pts.extend(x[rng.random(n) < (1 + 0.8 * x[:, 2]) / 1.8])
    return PointCloud(np.array(pts[:n]), name="warped sphere")


def test_alpha_zero_is_lesi(small_blob):
    for normalize in (True, False):
        a = describe(small_blob, "diffusion_map", alpha=0.0, t_rule="dmax", normalize=normalize, cache=False)
        b = describe(small_blob, "lesi", normalize=normalize, cache=False)
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12)


def test_alpha_one_removes_the_sampling_density():
    """Mean |mu_i / mu_1 - l(l+1) / 2| over l = 1..3 (15 eigenvalues) on a sphere sampled with density
    1 + 0.8 z, 30 neighbours, the median rule. Measured: 0.765 at alpha 0, 0.165 at alpha 1 (3,000
    points); 0.656 and 0.100 at 6,000. With the paper's dmax rule, 0.441 and 0.354: too flat a kernel."""
    pc = warped_sphere()
    ref = np.repeat([1.0, 3.0, 6.0], [3, 5, 7])

    def err(alpha, rule="median"):
        mu = compute_spectrum(pc, "graph", n_nonzero=15, cache=False, n_neighbors=30, t_rule=rule, alpha=alpha).nonzero()
        return float(np.mean(np.abs(mu / mu[0] - ref)))

    e0, e1 = err(0.0), err(1.0)
    assert e1 < 0.25 and e1 < 0.3 * e0, (e0, e1)
    assert err(1.0, "dmax") > 2 * e1  # the normalization needs a kernel that decays


def test_the_normalized_graph_by_hand():
    """A path a - b - c with weights 1 and 2: Q = (1, 3, 2); W_1 has 1/3 and 2/6 = 1/3; D_1 = (1/3, 2/3, 1/3)."""
    from specdesc.operators.graph import laplacian

    A, B = laplacian(3, np.array([[0, 1], [1, 2]]), np.array([1.0, 2.0]), "path", alpha=1.0)
    np.testing.assert_allclose(B.diagonal(), [1 / 3, 2 / 3, 1 / 3])
    np.testing.assert_allclose(A.toarray(), np.diag([1 / 3, 2 / 3, 1 / 3]) - np.array(
        [[0, 1 / 3, 0], [1 / 3, 0, 1 / 3], [0, 1 / 3, 0]]))
    from specdesc.mesh.shapes import icosphere
    from specdesc.operators.graph import graph

    with pytest.raises(SpecdescError, match="operator 'graph': alpha must be a number in \\[0, 1\\], got 2.0"):
        graph(icosphere(1), alpha=2.0)  # called directly, checked as the registry checks it


def test_the_diffusion_map_reads_only_a_graph_with_alpha():
    from specdesc import DESCRIPTORS

    assert DESCRIPTORS.get("diffusion_map").operators() == ["graph"]
    with pytest.raises(SpecdescError, match="operator 'cotangent' has no parameter alpha"):
        describe(blob(2), "diffusion_map", operator="cotangent", cache=False)
