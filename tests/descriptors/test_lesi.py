"""LESI against the paper's definition, computed independently of specdesc's code path."""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

import specdesc
from specdesc import Mesh, describe
from specdesc.mesh.shapes import blob, disjoint_union, icosphere, torus


def paper_lesi(verts, polygons, d=33, normalize=True):
    """Bashiri et al., Algorithm 1, written from the paper with plain scipy: edges of every polygon,
    w = exp(-|xi - xj|^2 / t), t = 2 dmax^2, L y = lambda D y, drop the zero, keep d."""
    edges = set()
    for f in polygons:
        for a, b in zip(f, list(f[1:]) + [f[0]]):
            edges.add((min(a, b), max(a, b)))
    e = np.array(sorted(edges))
    d2 = ((verts[e[:, 0]] - verts[e[:, 1]]) ** 2).sum(1)
    t = 2 * d2.max()
    n = len(verts)
    W = sp.coo_matrix((np.exp(-d2 / t), (e[:, 0], e[:, 1])), shape=(n, n))
    W = (W + W.T).tocsc()
    D = sp.diags(np.asarray(W.sum(1)).ravel()).tocsc()
    L = (D - W).tocsc()
    if n < 2000:
        import scipy.linalg as sla

        lam = sla.eigh(L.toarray(), D.toarray(), eigvals_only=True)[: d + 1]
    else:
        lam = np.sort(eigsh(L, k=d + 1, M=D, sigma=-1e-3, which="LM", return_eigenvectors=False))
    lam = lam[1:]
    return np.log(lam) - np.log(lam[0]) if normalize else lam


def test_matches_paper_definition_on_a_generated_mesh():
    m = blob(3, seed=21)
    np.testing.assert_allclose(describe(m, "lesi", cache=False), paper_lesi(m.verts, m.faces.tolist()), atol=1e-9)
    np.testing.assert_allclose(describe(m, "lesi", normalize=False, cache=False),
                               paper_lesi(m.verts, m.faces.tolist(), normalize=False), rtol=1e-9)


@pytest.mark.data
def test_tosca_cat0_matches_paper_definition(tosca_dir):
    path = tosca_dir / "cat0.off"
    # an independent reader: OFF -> arrays with numpy only
    tok = path.read_text().split()
    n, f = int(tok[1]), int(tok[2])
    verts = np.array(tok[4 : 4 + 3 * n], float).reshape(n, 3)
    faces = np.array(tok[4 + 3 * n : 4 + 3 * n + 4 * f], int).reshape(f, 4)[:, 1:]
    ref = paper_lesi(verts, faces.tolist())
    x = describe(path, "lesi", cache=False)
    assert x.shape == (33,) and x[0] == 0.0
    np.testing.assert_allclose(x, ref, rtol=1e-6, atol=1e-6)


def test_raw_lesi_exactly_scale_invariant():
    m = blob(3, seed=22)
    raw = describe(m, "lesi", normalize=False, cache=False)
    # a power-of-two scale changes no mantissa: bit-identical weights, bit-identical spectrum
    assert np.array_equal(describe(m.with_verts(m.verts * 4.0), "lesi", normalize=False, cache=False), raw)
    for s in (0.7, 13.0):
        np.testing.assert_allclose(describe(m.with_verts(m.verts * s), "lesi", normalize=False, cache=False),
                                   raw, rtol=1e-12)


def test_explicit_t_breaks_scale_invariance_as_it_should():
    m = blob(3, seed=22)
    t = 2 * float((np.diff(m.verts[m.edges], axis=1) ** 2).sum(-1).max())
    a = describe(m, "lesi", normalize=False, operator_params={"t": t}, cache=False)
    np.testing.assert_allclose(a, describe(m, "lesi", normalize=False, cache=False), rtol=1e-12)
    b = describe(m.with_verts(m.verts * 2), "lesi", normalize=False, operator_params={"t": t}, cache=False)
    assert not np.allclose(a, b, rtol=1e-3)


def test_two_disjoint_spheres_drop_two_zero_modes():
    one = icosphere(2)
    two = disjoint_union(one, one)
    spec = specdesc.compute_spectrum(two, "graph", k=10, cache=False)
    assert spec.n_components == 2 and list(spec.evals[:2]) == [0.0, 0.0] and spec.evals[2] > 1e-3
    x = describe(two, "lesi", normalize=False, n_eigs=8, cache=False)
    # each copy's spectrum appears twice: the union's nonzero eigenvalues pair up
    single = describe(one, "lesi", normalize=False, n_eigs=4, cache=False)
    np.testing.assert_allclose(x, np.repeat(single, 2), rtol=1e-8)


def test_isolated_vertex_removed_and_reported():
    s = blob(2, seed=23)
    m = Mesh(np.vstack([s.verts, [[9.0, 9.0, 9.0]]]), s.faces, name="with_isolated.off")
    spec = specdesc.compute_spectrum(m, "graph", k=6, cache=False)
    assert spec.cleaning["unreferenced_verts"] == 1 and spec.n_verts == s.n_verts and spec.n_components == 1
    np.testing.assert_allclose(describe(m, "lesi", cache=False), describe(s, "lesi", cache=False), atol=1e-12)


def test_quad_mesh_uses_quad_edges_only():
    q = torus(12, 8, quads=True)
    x = describe(q, "lesi", normalize=False, n_eigs=20, cache=False)
    np.testing.assert_allclose(x, paper_lesi(q.verts, q.faces.tolist(), d=20, normalize=False), rtol=1e-9)
    tri = torus(12, 8)  # the same grid split into triangles has extra diagonal edges
    assert not np.allclose(x, describe(tri, "lesi", normalize=False, n_eigs=20, cache=False), rtol=1e-3)


def test_normalized_first_entry_zero_and_monotone():
    x = describe(blob(3, seed=24), "lesi", cache=False)
    assert x[0] == 0.0 and (np.diff(x) >= 0).all()
