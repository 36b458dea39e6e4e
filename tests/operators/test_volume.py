"""The solid's spectrum (issue 35): tetrahedral meshes, their files, the enclosed solid and the volume operator,
held to the unit ball's analytic spectrum, to a hand-assembled finite-element matrix and to scale invariance."""

import numpy as np
import pytest

import specdesc
from specdesc import SpecdescError
from specdesc.mesh.shapes import blob, icosphere

pytest.importorskip("tetgen", reason="the volume operator's mesher comes with the test extra (pip install '.[test]')")
pytest.importorskip("meshio", reason="tetrahedral files are read through meshio (the test extra)")

from specdesc.mesh.tetmesh import TetMesh, read_tetmesh, signed_volumes, write_tetmesh  # noqa: E402
from specdesc.mesh.tetrahedralize import closed_surface_problem, tetrahedralize  # noqa: E402
from specdesc.operators.volume import fem_matrices  # noqa: E402

# the unit ball's Laplacian: Neumann eigenvalues are squares of the zeros of j_l', Dirichlet of j_l
# (multiplicity 2l + 1), from the tables of spherical Bessel zeros
NEUMANN = [(4.3330, 3), (11.1696, 5)]  # 2.0816^2 (l = 1), 3.3421^2 (l = 2)
DIRICHLET = [(np.pi**2, 1), (20.1907, 3)]  # pi^2 (l = 0), 4.4934^2 (l = 1)


@pytest.fixture(scope="module")
def balls():
    """The unit ball meshed by TetGen from icospheres of 162 and 642 vertices: h halves from one to the next (the
    lattice mesher's convergence: tests/mesh/test_stuffing.py)."""
    return [tetrahedralize(icosphere(level), mesher="tetgen", edge_length=1.0, cache=False) for level in (2, 3)]


def _first_of_each_cluster(evals, clusters):
    out, i = [], 0
    for _, mult in clusters:
        out.append(evals[i : i + mult])
        i += mult
    return out


@pytest.mark.parametrize("boundary,clusters", [("neumann", NEUMANN), ("dirichlet", DIRICHLET)])
def test_the_unit_balls_spectrum_converges_at_the_rate_of_linear_elements(balls, boundary, clusters):
    """Full linear-FEM mass (conforming): each cluster's eigenvalues approach the analytic value from above, the
    error falls about fourfold when h halves (O(h^2)), and the cluster's multiplicity shows."""
    n = sum(m for _, m in clusters)
    errors = []
    for ball in balls:
        s = specdesc.compute_spectrum(ball, "volume", mass="full", boundary=boundary, k=n + (boundary == "neumann"),
                                      cache=False)
        lam = s.evals[1:] if boundary == "neumann" else s.evals
        if boundary == "neumann":
            assert s.evals[0] == 0.0 and s.n_components == 1
        groups = _first_of_each_cluster(lam, clusters)
        errors.append([float(g.mean()) - exact for g, (exact, _) in zip(groups, clusters)])
        for g, (exact, _) in zip(groups, clusters):
            assert np.ptp(g) < 0.02 * exact  # the multiplicity: one cluster, not spread values
    errors = np.array(errors)
    assert (errors > 0).all(), errors  # conforming elements on a full mass: from above
    order = np.log2(errors[0] / errors[1])
    assert (order > 1.7).all(), f"observed orders {order} (linear elements: 2)"
    assert (np.abs(errors[1]) / [c for c, _ in clusters] < 0.04).all()


def test_the_lumped_ball_is_within_a_percent_and_the_volume_is_the_meshes(balls):
    ball = balls[1]
    s = specdesc.compute_spectrum(ball, "volume", k=4, cache=False)
    np.testing.assert_allclose(s.evals[1:4], 4.3330, rtol=0.01)
    assert s.dim == 3 and s.volume == pytest.approx(ball.volume) and s.measure == s.volume
    assert ball.volume == pytest.approx(4 / 3 * np.pi, rel=0.02)  # the inscribed polyhedron's volume


def test_fem_matrices_equal_a_hand_assembled_linear_fem():
    """libigl's cotangent stiffness and mass on tetrahedra against the textbook P1 element matrices:
    ``K_e = V_e G G^T`` (G the barycentric gradients) and ``M_e = V_e / 20 (1 + delta_ij)``."""
    tet = tetrahedralize(blob(1, seed=3), mesher="tetgen", edge_length=1.0, cache=False)
    V, T = tet.verts, tet.tets
    n = tet.n_verts
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    for t in T:
        P = V[t]
        E = np.hstack([np.ones((4, 1)), P])  # rows (1, x, y, z): barycentric coordinates are its inverse's rows
        C = np.linalg.inv(E)
        G = C[1:].T  # (4, 3) gradients
        vol = abs(np.linalg.det(E)) / 6.0
        K[np.ix_(t, t)] += vol * G @ G.T
        M[np.ix_(t, t)] += vol / 20.0 * (np.ones((4, 4)) + np.eye(4))
    A, B = fem_matrices(tet, mass="full")
    np.testing.assert_allclose(A.toarray(), K, atol=1e-12 * np.abs(K).max())
    np.testing.assert_allclose(B.toarray(), M, atol=1e-14 * M.max())
    A, B = fem_matrices(tet, mass="barycentric")
    np.testing.assert_allclose(B.diagonal(), M.sum(axis=1), rtol=1e-12)  # a quarter of each tetrahedron


def test_dirichlet_keeps_the_interior_and_has_no_zero_mode(balls):
    ball = balls[0]
    A, B = fem_matrices(ball, boundary="dirichlet")
    assert A.shape[0] == ball.n_verts - len(ball.boundary_vertices)
    s = specdesc.compute_spectrum(ball, "volume", boundary="dirichlet", k=3, cache=False)
    assert s.n_components == 0 and s.evals[0] > 5


def test_a_surface_and_its_solid_give_one_spectrum_and_shapedna_is_scale_free():
    surface = blob(3, seed=5)
    solid = tetrahedralize(surface, cache=False)  # the operator's defaults: the lattice mesher
    a = specdesc.compute_spectrum(surface, "volume", k=8, cache=False).evals
    b = specdesc.compute_spectrum(solid, "volume", k=8, cache=False).evals
    np.testing.assert_allclose(a, b, rtol=1e-10)
    # the solid scaled (a mesher's solid of a scaled surface differs slightly: the normalization is tested on one mesh)
    big = solid.with_verts(3.0 * solid.verts)
    for normalize in ("area", "volume", "reweight"):
        x = specdesc.describe(solid, "shapedna", operator="volume", normalize=normalize, n_eigs=6, cache=False)
        y = specdesc.describe(big, "shapedna", operator="volume", normalize=normalize, n_eigs=6, cache=False)
        if normalize == "reweight":  # l_i / i^(2/3): scales as the eigenvalues, 1/9
            np.testing.assert_allclose(y * 9.0, x, rtol=1e-6)
            lam = specdesc.compute_spectrum(solid, "volume", n_nonzero=6, cache=False).nonzero(6)
            np.testing.assert_allclose(x, lam / np.arange(1, 7) ** (2 / 3), rtol=1e-10)
        else:  # l_i V^(2/3): the same at any scale
            np.testing.assert_allclose(y, x, rtol=1e-6)
    c1 = specdesc.describe(solid, "cshapedna", operator="volume", n_eigs=12, n_coeffs=4, cache=False)
    c2 = specdesc.describe(big, "cshapedna", operator="volume", n_eigs=12, n_coeffs=4, cache=False)
    np.testing.assert_allclose(c2, c1, rtol=1e-6)


def test_descriptors_of_surface_eigenvectors_refuse_the_volume_operator():
    with pytest.raises(SpecdescError, match="reads eigenvectors on the surface"):
        specdesc.describe(icosphere(2), "hks", operator="volume", cache=False)


def test_an_open_surface_is_refused_by_tetgen_in_one_line_and_filled_by_the_lattice():
    mesh = icosphere(3)
    holed = mesh.select_faces(np.arange(mesh.n_faces) > 0).renamed("holed.off")
    assert closed_surface_problem(holed) == "3 open boundary edges (the surface has holes)"
    with pytest.raises(SpecdescError) as exc:
        specdesc.compute_spectrum(holed, "volume", mesher="tetgen", k=5, cache=False)
    text = str(exc.value)
    assert text.startswith("holed.off:") and "open boundary edges" in text and "'lattice'" in text
    assert "ftetwild" in text and "\n" not in text
    s = specdesc.compute_spectrum(holed, "volume", k=5, cache=False)  # the default mesher fills it
    whole = specdesc.compute_spectrum(mesh, "volume", k=5, cache=False)
    np.testing.assert_allclose(s.evals[1:], whole.evals[1:], rtol=0.01)
    assert s.volume == pytest.approx(whole.volume, rel=0.01)


def test_the_tetrahedralization_is_kept_and_served(tmp_path):
    mesh = icosphere(2)
    first = tetrahedralize(mesh, cache=tmp_path)
    assert len(list(tmp_path.rglob("*.npz"))) == 1
    again = tetrahedralize(mesh, cache=tmp_path)
    assert again.fingerprint() == first.fingerprint()
    finer = tetrahedralize(mesh, edge_length=0.7, cache=tmp_path)  # another size: another entry
    assert finer.n_verts > first.n_verts and len(list(tmp_path.rglob("*.npz"))) == 2


def test_tetmesh_orients_its_tetrahedra_and_refuses_bad_ones():
    v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    tet = TetMesh(v, [[1, 0, 2, 3]])  # negatively oriented as given
    assert signed_volumes(tet.verts, tet.tets)[0] == pytest.approx(1 / 6)
    assert len(tet.boundary_faces) == 4 and tet.boundary().is_closed()
    for tets, fault in [([[0, 1, 2, 4]], "refers to vertex 4"), ([[0, 1, 1, 3]], "repeat a vertex"),
                        ([[0, 1, 2, 3]], None)]:
        if fault:
            with pytest.raises(SpecdescError, match=fault):
                TetMesh(v, tets, name="bad.msh")
    with pytest.raises(SpecdescError, match="zero volume"):
        TetMesh([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 0, 1]], [[0, 1, 2, 3]])
    with pytest.raises(SpecdescError, match="used by no tetrahedron"):
        TetMesh(v + [[5, 5, 5]], [[0, 1, 2, 3]])
    regular = TetMesh([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], [[0, 1, 2, 3]])
    q = regular.quality()
    assert q["min_radius_ratio"] == pytest.approx(1.0) and q["min_dihedral"] == pytest.approx(70.528779, abs=1e-5)


@pytest.mark.parametrize("suffix", [".msh", ".vtu", ".vtk", ".mesh"])
def test_tetrahedral_files_round_trip_and_read_shape_knows_them(tmp_path, suffix):
    tet = tetrahedralize(icosphere(1), edge_length=0.5, cache=False)
    path = write_tetmesh(tet, tmp_path / f"ball{suffix}")
    back = specdesc.read_shape(path)
    assert isinstance(back, TetMesh) and back.n_tets == tet.n_tets
    np.testing.assert_allclose(back.verts, tet.verts, rtol=1e-6, atol=1e-9)
    assert back.volume == pytest.approx(tet.volume, rel=1e-6)


def test_a_file_without_tetrahedra_is_refused_naming_what_it_holds(tmp_path):
    import meshio

    p = tmp_path / "surface.vtu"
    meshio.write(p, meshio.Mesh(np.eye(3), [("triangle", np.array([[0, 1, 2]]))]))
    with pytest.raises(SpecdescError, match=r"no linear tetrahedra in the file \(its cells: triangle\)") as exc:
        read_tetmesh(p)
    assert str(p) in str(exc.value)
    with pytest.raises(SpecdescError, match="no such file"):
        read_tetmesh(tmp_path / "missing.msh")


def test_a_new_mesher_version_is_a_new_spectrum(tmp_path, monkeypatch):
    """A surface's volume spectrum is kept under a key that holds the mesher's version: a cached spectrum of
    the old mesher's solid is not served once the mesher changes."""
    import sys

    tetra = sys.modules["specdesc.mesh.tetrahedralize"]  # the module (the package exports its function by that name)
    mesh = icosphere(2)
    specdesc.compute_spectrum(mesh, "volume", k=4, cache=tmp_path)
    specdesc.compute_spectrum(mesh, "volume", k=4, cache=tmp_path)
    assert len(list(tmp_path.rglob("*.npz"))) == 1  # served the second time
    monkeypatch.setattr(tetra, "TET_CACHE_VERSION", tetra.TET_CACHE_VERSION + 1)
    specdesc.compute_spectrum(mesh, "volume", k=4, cache=tmp_path)
    assert len(list(tmp_path.rglob("*.npz"))) == 2
