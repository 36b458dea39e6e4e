import numpy as np

from specdesc import Mesh, clean_mesh
from specdesc.mesh.clean import clean_shape
from specdesc.mesh.shapes import disjoint_union, icosphere


def test_isolated_vertex_removed_and_reported():
    s = icosphere(2)
    m = Mesh(np.vstack([s.verts, [[5.0, 5.0, 5.0]]]), s.faces, name="iso")
    out, rep = clean_mesh(m)
    assert rep.unreferenced_verts == 1 and out.n_verts == s.n_verts
    assert rep.vertex_map[-1] == -1 and (rep.vertex_map[:-1] == np.arange(s.n_verts)).all()
    assert "1 unreferenced" in str(rep)
    assert rep.n_components == 1


def test_repeated_index_duplicate_and_zero_area_faces():
    v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 0, 0]]
    f = [[0, 1, 2], [2, 1, 0], [1, 3, 2], [1, 1, 2], [0, 1, 4]]  # duplicate (reversed), repeated, collinear
    out, rep = clean_mesh(Mesh(v, f), drop_zero_area=True)
    assert (rep.duplicate_faces, rep.repeated_index_faces, rep.zero_area_faces) == (1, 1, 1)
    assert out.faces.tolist() == [[0, 1, 2], [1, 3, 2]]
    assert rep.unreferenced_verts == 1 and out.n_verts == 4  # vertex 4 only lived in the collinear face
    out2, rep2 = clean_mesh(Mesh(v, f), drop_zero_area=False)
    assert rep2.zero_area_faces == 0 and out2.n_faces == 3


def _same_cleaning(a, b):
    return (np.array_equal(a[0].verts, b[0].verts) and np.array_equal(a[0].faces, b[0].faces)
            and a[1].as_dict() == b[1].as_dict() and np.array_equal(a[1].vertex_map, b[1].vertex_map))


def test_clean_shape_cleans_once_for_both_operators_only_when_no_face_has_zero_area():
    # a duplicate face and an unreferenced vertex, no zero-area face: one cleaning serves both flags,
    # whichever comes first, and equals what clean_mesh gives for each
    s = icosphere(2)
    v, f = np.vstack([s.verts, [[5.0, 5.0, 5.0]]]), np.vstack([s.faces, s.faces[:1]])
    for first in (False, True):
        m = Mesh(v, f)
        a, b = clean_shape(m, drop_zero_area=first), clean_shape(m, drop_zero_area=not first)
        assert a is b
        for flag, got in ((first, a), (not first, b)):
            assert _same_cleaning(got, clean_mesh(Mesh(v, f), drop_zero_area=flag))
    # with a zero-area face the two cleanings differ, and each is clean_mesh's own
    v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 0, 0]]
    f = [[0, 1, 2], [1, 3, 2], [0, 1, 4]]
    for first in (False, True):
        m = Mesh(v, f)
        a, b = clean_shape(m, drop_zero_area=first), clean_shape(m, drop_zero_area=not first)
        assert a is not b and a[0].n_faces + b[0].n_faces == 5
        for flag, got in ((first, a), (not first, b)):
            assert _same_cleaning(got, clean_mesh(Mesh(v, f), drop_zero_area=flag))


def test_clean_mesh_is_identity_on_clean_input():
    m = icosphere(2)
    out, rep = clean_mesh(m, drop_zero_area=True)
    assert out is m and not rep.changed and rep.messages() == []


def test_components_counted():
    m = disjoint_union(icosphere(1), icosphere(1), icosphere(1))
    _, rep = clean_mesh(m)
    assert rep.n_components == 3


def soup_of(m: Mesh, jitter: float = 0.0, seed: int = 0) -> Mesh:
    """Every triangle with its own three corners, as STL-derived files are."""
    t = m.triangles
    v = m.verts[t.ravel()]
    if jitter:
        v = v + np.random.default_rng(seed).uniform(-jitter, jitter, v.shape)
    return Mesh(v, np.arange(3 * len(t)).reshape(-1, 3), name="soup.off")


def test_a_triangle_soup_is_welded_and_described_like_its_mesh():
    """The trial's finding: a soup gave LESI `0 0 0 0 8.9e-12 ...` and a repeated Shape-DNA value."""
    from specdesc import describe

    m = icosphere(3)
    soup = soup_of(m)
    out, rep = clean_mesh(soup)
    assert (rep.welded_verts, rep.n_verts, rep.n_components, rep.unreferenced_verts) == (3 * 1280 - 642, 642, 1, 0)
    assert "welded 3198 vertices" in str(rep) and rep.as_dict()["welded_verts"] == 3198
    assert (out.verts[rep.vertex_map] == soup.verts).all()  # every input vertex maps to its position
    for name in ("lesi", "shapedna"):
        np.testing.assert_allclose(describe(soup, name, cache=False), describe(m, name, cache=False), rtol=1e-9,
                                   atol=1e-9)


def test_a_seam_left_unwelded_no_longer_halves_the_first_eigenvalue():
    from specdesc import describe

    m = icosphere(3)
    seam = np.flatnonzero(np.abs(m.verts[:, 2]) < 1e-9)  # the equator
    v = np.vstack([m.verts, m.verts[seam]])
    twin = np.arange(len(m.verts))
    twin[seam] = len(m.verts) + np.arange(len(seam))
    upper = m.verts[m.faces].mean(axis=1)[:, 2] > 0
    f = np.where(upper[:, None], twin[m.faces], m.faces)  # the northern faces use the copies
    cut = Mesh(v, f, name="seam.off")
    assert clean_mesh(cut)[1].welded_verts == len(seam) > 0
    np.testing.assert_allclose(describe(cut, "shapedna", cache=False), describe(m, "shapedna", cache=False), rtol=1e-9)


def test_a_jittered_soup_is_reported_and_a_tolerance_welds_it(caplog):
    import logging

    soup = soup_of(icosphere(2), jitter=1e-9)
    with caplog.at_level(logging.WARNING):
        _, rep = clean_mesh(soup)
    assert rep.welded_verts == 0 and rep.n_components == 320 and rep.suspicious_components
    assert "soup.off: 320 connected components for 320 faces: a triangle soup" in caplog.text
    out, rep = clean_mesh(soup, weld_tolerance=1e-6)
    assert rep.n_components == 1 and out.n_verts == 162 and not rep.suspicious_components
    assert not clean_mesh(disjoint_union(icosphere(1), icosphere(1)))[1].suspicious_components


def test_signed_zeros_are_one_position():
    v = [[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [-0.0, 0, 0], [0, 0, 1]]
    out, rep = clean_mesh(Mesh(v, [[0, 1, 2], [3, 2, 4]]))
    assert rep.welded_verts == 1 and out.n_verts == 4 and rep.n_components == 1


def test_a_solver_failure_is_the_packages_error(monkeypatch):
    import pytest

    from specdesc import SpecdescError, compute_spectrum
    from specdesc.spectrum import compute as compute_mod

    def fail(*a, **k):
        raise np.linalg.LinAlgError("Eigenvalues did not converge")

    monkeypatch.setattr(compute_mod, "eigensolve", fail)
    with pytest.raises(SpecdescError, match=r"ball\.off: the eigensolver failed on the graph operator .*LinAlgError"):
        compute_spectrum(icosphere(1).renamed("ball.off"), "graph", k=5, cache=False)
