"""The lattice mesher (specdesc.mesh.stuffing): the solid inside a surface as a cut lattice of tetrahedra,
held to the unit ball's and a box's analytic Neumann spectra, to LaPy's solver on the same tetrahedra,
and to surfaces TetGen refuses (holes, self-intersections, inward orientation)."""

import numpy as np
import pytest

import specdesc
from specdesc import SpecdescError
from specdesc.mesh import Mesh
from specdesc.mesh.shapes import icosphere
from specdesc.mesh.stuffing import lattice_tetrahedralize
from specdesc.mesh.tetmesh import TetMesh, signed_volumes
from specdesc.mesh.tetrahedralize import closed_surface_problem, tetrahedralize

NEUMANN_1 = 4.3330  # the unit ball: 2.0816^2, three times
DIRICHLET_1 = np.pi**2


def _box(a, b, c, n=8):
    """The closed surface of [0, a] x [0, b] x [0, c], each face an n x n grid of split squares, outward."""
    verts, faces = [], []
    u = np.linspace(0.0, 1.0, n + 1)
    U, W = np.meshgrid(u, u, indexing="ij")
    grid = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    quads = np.stack([grid[:-1, :-1], grid[1:, :-1], grid[1:, 1:], grid[:-1, 1:]], -1).reshape(-1, 4)
    tri = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    for axis in range(3):
        for side in (0.0, 1.0):
            p = np.zeros(((n + 1) ** 2, 3))
            i, j = [x for x in range(3) if x != axis]
            p[:, axis], p[:, i], p[:, j] = side, U.ravel(), W.ravel()
            t = tri if (side == 1.0) == ((j - i) % 3 == 1) else tri[:, ::-1]  # outward by the right-hand rule
            faces.append(t + sum(len(v) for v in verts))
            verts.append(p)
    V = np.concatenate(verts) * [a, b, c]
    key, inv = np.unique(np.round(V, 9), axis=0, return_inverse=True)
    return Mesh(key, inv.reshape(-1)[np.concatenate(faces)], name="box")


def _first_cluster(solid, boundary, size):
    s = specdesc.compute_spectrum(solid, "volume", mass="full", boundary=boundary, k=size + (boundary == "neumann"),
                                  cache=False)
    lam = s.evals[1:] if boundary == "neumann" else s.evals
    return float(lam[:size].mean())


@pytest.fixture(scope="module")
def fine_sphere():
    return icosphere(5)  # 10,242 vertices: its own distance from the ball (2e-3) is far below the lattice's


def test_the_ball_converges_at_second_order_in_the_spacing(fine_sphere):
    """Full mass, conforming: the first Neumann and Dirichlet clusters approach the analytic values from above
    and the error falls about fourfold when the spacing halves (the cut boundary is second order, as are
    linear elements)."""
    errors = []
    for spacing in (0.2, 0.1):
        solid = TetMesh(*lattice_tetrahedralize(fine_sphere.verts, fine_sphere.triangles, spacing))
        errors.append([_first_cluster(solid, "neumann", 3) - NEUMANN_1, _first_cluster(solid, "dirichlet", 1)
                       - DIRICHLET_1])
    errors = np.array(errors)
    assert (errors > 0).all(), errors
    order = np.log2(errors[0] / errors[1])
    assert (order > 1.6).all(), f"observed orders {order}"
    assert (errors[1] / [NEUMANN_1, DIRICHLET_1] < 0.012).all(), errors


def test_a_box_has_its_analytic_neumann_spectrum():
    """pi^2 (l^2/a^2 + m^2/b^2 + n^2/c^2) for a 1 x 1.3 x 1.7 box: its first six, approached from above at
    second order as the spacing halves (full mass), within 1% at the finer one."""
    a, b, c = 1.0, 1.3, 1.7
    exact = np.array(sorted(np.pi**2 * (l**2 / a**2 + m**2 / b**2 + n**2 / c**2)
                            for l in range(4) for m in range(4) for n in range(4))[1:7])
    errors = []
    for spacing in (0.1, 0.05):
        solid = TetMesh(*lattice_tetrahedralize(*_parts(_box(a, b, c)), spacing))
        assert solid.volume == pytest.approx(a * b * c, rel=0.01)  # edges and corners rounded off by O(s^2)
        lam = specdesc.compute_spectrum(solid, "volume", mass="full", k=7, cache=False).evals[1:]
        errors.append(lam / exact - 1)
    errors = np.array(errors)
    assert (errors > 0).all(), errors
    assert (np.log2(errors[0] / errors[1]) > 1.6).all(), errors
    assert (errors[1] < 0.01).all(), errors


def _parts(mesh):
    return mesh.verts, mesh.triangles


def test_eigenvalues_equal_lapys_on_the_same_tetrahedra(fine_sphere):
    """LaPy 1.7's Solver(TetMesh(v, t), lump=...) on the very same solid: lumped and full mass, Neumann, 1e-8."""
    lapy = pytest.importorskip("lapy")
    v, t = lattice_tetrahedralize(fine_sphere.verts, fine_sphere.triangles, 0.25)
    solid = TetMesh(v, t)
    for lump, mass in ((True, "barycentric"), (False, "full")):
        theirs, _ = lapy.Solver(lapy.TetMesh(solid.verts, solid.tets), lump=lump).eigs(k=12)
        ours = specdesc.compute_spectrum(solid, "volume", mass=mass, k=12, cache=False).evals
        assert abs(theirs[0]) < 1e-8 and ours[0] == 0.0
        np.testing.assert_allclose(ours[1:], np.sort(theirs)[1:], rtol=1e-8)


def test_the_solid_is_conforming_and_its_boundary_is_the_surface(fine_sphere):
    """Every face is shared by at most two tetrahedra and the faces used once form a closed manifold surface
    lying on the sphere (a quad split two ways by its two elements would leave faces inside), and the
    elements are well shaped (snapping: no slivers)."""
    spacing = 0.15
    v, t = lattice_tetrahedralize(fine_sphere.verts, fine_sphere.triangles, spacing)
    assert (signed_volumes(v, t) > 0).all()
    faces = np.sort(t[:, [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]]].reshape(-1, 3), axis=1)
    _, uses = np.unique(faces, axis=0, return_counts=True)
    assert uses.max() == 2
    solid = TetMesh(v, t)
    surface = solid.boundary()
    assert closed_surface_problem(surface) is None
    r = np.linalg.norm(surface.verts, axis=1)
    assert np.abs(r - 1).max() < 0.01  # on the sphere, to second order in the spacing (0.15^2 / 2)
    assert surface.area == pytest.approx(fine_sphere.area, rel=0.01)
    assert solid.quality()["min_dihedral"] > 5.0


def _holed(mesh, cap):
    keep = mesh.verts[mesh.triangles].mean(axis=1)[:, 2] < cap
    return mesh.select_faces(keep)


def test_surfaces_tetgen_refuses_are_filled(fine_sphere):
    """A sphere with a hole, two spheres that intersect, and a sphere oriented inward: the winding number
    says where inside is, so each is filled (TetGen refuses the first two)."""
    holed = _holed(icosphere(4), 0.9)
    assert "open boundary edges" in closed_surface_problem(holed)
    v, t = lattice_tetrahedralize(holed.verts, holed.triangles, 0.1)
    assert signed_volumes(v, t).sum() == pytest.approx(4 * np.pi / 3, rel=0.02)  # the cap is closed across

    d = 1.0  # two unit spheres, centres 1 apart, as one self-intersecting surface: their union
    s = icosphere(4)
    both = Mesh(np.concatenate([s.verts, s.verts + [d, 0, 0]]), np.concatenate([s.triangles, s.triangles + s.n_verts]))
    lens = np.pi * (4 + d) * (2 - d) ** 2 / 12
    v, t = lattice_tetrahedralize(both.verts, both.triangles, 0.1)
    assert signed_volumes(v, t).sum() == pytest.approx(2 * 4 * np.pi / 3 - lens, rel=0.02)
    assert TetMesh(v, t).boundary().n_faces > 0

    inward = Mesh(s.verts, s.triangles[:, ::-1])
    v2, t2 = lattice_tetrahedralize(inward.verts, inward.triangles, 0.1)
    v1, t1 = lattice_tetrahedralize(s.verts, s.triangles, 0.1)
    assert signed_volumes(v2, t2).sum() == pytest.approx(signed_volumes(v1, t1).sum(), rel=1e-12)


def test_tetrahedralize_takes_the_lattice_and_names_its_faults(tmp_path):
    holed = _holed(icosphere(3), 0.9).renamed("holed.off")
    solid = tetrahedralize(holed, mesher="lattice", edge_length=1.0, cache=tmp_path)
    assert solid.name == "holed.off" and solid.volume == pytest.approx(4 * np.pi / 3, rel=0.05)
    assert tetrahedralize(holed, mesher="lattice", edge_length=1.0, cache=tmp_path).fingerprint() == solid.fingerprint()
    coarse = tetrahedralize(holed, mesher="lattice", edge_length=40.0, cache=False)  # nothing inside: refined
    assert coarse.n_verts > 4
    with pytest.raises(SpecdescError, match=r"holed\.off.*lies inside"):  # ... at most three times
        tetrahedralize(holed, mesher="lattice", edge_length=1000.0, cache=False)
    with pytest.raises(SpecdescError, match="spacing must be positive"):
        lattice_tetrahedralize(holed.verts, holed.triangles, 0.0)
