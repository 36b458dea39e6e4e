"""The SHREC'10 transformations that change the connectivity: remesh, flips, topology (welds)."""

import numpy as np
import pytest

import specdesc.perturbations.flips
import specdesc.perturbations.remesh
import specdesc.perturbations.topology  # noqa: F401
from specdesc import SpecdescError
from specdesc.mesh.core import Mesh
from specdesc.mesh.shapes import blob, disjoint_union, icosphere, torus
from specdesc.perturbations import PERTURBATIONS, perturb
from specdesc.perturbations.flips import flips
from specdesc.perturbations.remesh import hausdorff_to, remesh
from specdesc.perturbations.topology import topology


def _edge_keys(m: Mesh) -> set:
    return {(int(a), int(b)) for a, b in m.edges}


def _euler(m: Mesh) -> int:
    return m.n_verts - len(m.edges) + m.n_faces


def _edge_face_counts(m: Mesh) -> np.ndarray:
    t = m.triangles
    e = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    return np.unique(e, axis=0, return_counts=True)[1]


def stadium_tube(n_u: int = 160, n_v: int = 20, half_length: float = 2.0, bend: float = 0.4, r: float = 0.3) -> Mesh:
    """A closed tube of radius ``r`` around a stadium (two straight runs 2 * ``bend`` apart joined by
    half circles): its straight runs face each other across a gap of 2 * (bend - r), far apart
    along the surface except near the bends."""
    runs, arc = 2 * half_length, np.pi * bend
    s = np.arange(n_u) * (2 * (runs + arc) / n_u)  # arc length along the centre line
    c, tang = np.zeros((n_u, 2)), np.zeros((n_u, 2))
    for i, si in enumerate(s):
        if si < runs:  # bottom run, +x
            c[i], tang[i] = (-half_length + si, -bend), (1, 0)
        elif si < runs + arc:
            a = -np.pi / 2 + (si - runs) / bend
            c[i], tang[i] = (half_length + bend * np.cos(a), bend * np.sin(a)), (-np.sin(a), np.cos(a))
        elif si < 2 * runs + arc:  # top run, -x
            c[i], tang[i] = (half_length - (si - runs - arc), bend), (-1, 0)
        else:
            a = np.pi / 2 + (si - 2 * runs - arc) / bend
            c[i], tang[i] = (-half_length + bend * np.cos(a), bend * np.sin(a)), (-np.sin(a), np.cos(a))
    out = np.stack([tang[:, 1], -tang[:, 0]], axis=1)  # in-plane normal, away from the stadium's centre
    w = np.arange(n_v) * (2 * np.pi / n_v)
    rad = r * np.cos(w)[None, :, None] * out[:, None, :]
    xy = c[:, None, :] + rad
    verts = np.concatenate([xy, np.broadcast_to(r * np.sin(w)[None, :, None], (n_u, n_v, 1))], axis=2).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n_u), np.arange(n_v), indexing="ij")
    idx = lambda a, b: (a % n_u) * n_v + (b % n_v)
    q = np.stack([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)], axis=-1).reshape(-1, 4)
    return Mesh(verts, np.concatenate([q[:, [0, 1, 2]], q[:, [0, 2, 3]]]), name="stadium_tube")


def two_spheres(gap: float = 0.05) -> Mesh:
    return disjoint_union(icosphere(3), icosphere(3), offsets=[(0, 0, 0), (2 + gap, 0, 0)])


# --- strength validation, shared --------------------------------------------------------------------------


@pytest.mark.parametrize("func", [remesh, flips, topology])
@pytest.mark.parametrize("bad", [0, 6, 2.5, True, "3"])
def test_strength_outside_one_to_five_is_refused(func, bad):
    with pytest.raises(SpecdescError, match="strength"):
        func(icosphere(2), strength=bad)


def test_registered_with_their_parameters():
    assert {"remesh", "flips", "topology"} <= set(PERTURBATIONS.names())
    assert PERTURBATIONS.parameters("flips") == {"strength": 3, "fraction": None}
    assert PERTURBATIONS.parameters("remesh") == {"strength": 3, "edge_length": None}
    assert PERTURBATIONS.parameters("topology") == {"strength": 3, "n_welds": None, "max_gap": 0.05,
                                                    "min_ratio": 4.0}


@pytest.mark.parametrize("func, param, bad", [(remesh, "edge_length", 0.0), (remesh, "edge_length", 1.5),
                                               (flips, "fraction", 0.0), (flips, "fraction", 1.2),
                                               (topology, "n_welds", 0), (topology, "n_welds", 1.5)])
def test_override_parameters_are_validated(func, param, bad):
    with pytest.raises(SpecdescError, match=param):
        func(icosphere(2), **{param: bad})


# --- remesh ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("mesh, strength", [(icosphere(4), 4), (blob(4, seed=3), 5), (torus(48, 24), 5),
                                            (torus(40, 20, quads=True), 4)])
def test_remesh_count_near_prediction_and_surface_close(mesh, strength):
    """Measured (quadric collapse): vertex count / (2 A / (sqrt(3) L^2)) 1.000..1.002 on these shapes (1.00..1.08
    on every TOSCA shape at every strength), the two-sided Hausdorff distance <= 0.06 L here (<= 0.92 L on
    TOSCA), the area within 0.08% here. Asserted: the count within [0.95, 1.1], Hausdorff < 0.25 L both ways,
    the area within 1%."""
    out = remesh(mesh, strength=strength)
    c = (0.010, 0.014, 0.020, 0.028, 0.040)[strength - 1]
    L = c * np.sqrt(mesh.area)
    predicted = 2 * mesh.area / (np.sqrt(3) * L**2)
    assert 0.95 <= out.n_verts / predicted <= 1.1
    assert hausdorff_to(out, mesh) < 0.25 * L
    assert hausdorff_to(mesh, out) < 0.25 * L  # nothing lost
    assert out.is_closed() and out.components()[0] == 1 and out.name == mesh.name
    assert out.n_verts != mesh.n_verts  # a triangulation at the strength's resolution, not the input's
    np.testing.assert_allclose(out.area, mesh.area, rtol=0.01)


@pytest.mark.data
def test_remesh_keeps_the_surface_where_isotropic_remeshing_lost_it(tosca_dir):
    """Issue 22: the isotropic remeshing lost thin parts: horse0 at strength 2 lost 5.5% of its area and
    moved its first 33 nonzero cotangent eigenvalues by a median 11.1% (5.0% area-normalized), where an
    independent remeshing to 5,000 vertices moved them 0.7%. Measured with the quadric collapse alone: -0.0%
    and 0.3%; with the tangential relaxation after it (issue 32, a resampling): -0.7% and 1.1%, two-sided
    Hausdorff 0.37 L."""
    import specdesc

    m = specdesc.read_mesh(tosca_dir / "horse0.off")
    out = remesh(m, strength=2)
    a = specdesc.compute_spectrum(m, "cotangent", n_nonzero=33, cache=False)
    b = specdesc.compute_spectrum(out, "cotangent", n_nonzero=33, cache=False)
    assert abs(b.area / a.area - 1) < 0.015
    assert np.median(np.abs(b.nonzero(33) / a.nonzero(33) - 1)) < 0.02
    L = 0.014 * np.sqrt(m.area)
    assert max(hausdorff_to(out, m), hausdorff_to(m, out)) < 0.6 * L


@pytest.mark.parametrize("mesh, strength", [(icosphere(5), 1), (icosphere(4), 4), (blob(4, seed=3), 5)])
def test_remesh_is_a_resampling_few_input_vertices_survive(mesh, strength):
    """Issue 32: the collapse alone kept many of the input's own vertices (a coarser triangulation of the
    input, not a resampling); the relaxation moves them along the surface. Measured on TOSCA: at most 6%
    (strength 1) after it, 43% median before; here the collapse alone keeps more than the relaxed result."""
    from specdesc.perturbations.downsample import _collapse
    from specdesc.perturbations.remesh import QUALITY, SURVIVING_BOUND, TABLE, surviving_fraction

    L = TABLE[strength - 1] * np.sqrt(mesh.area)
    out = remesh(mesh, strength=strength)
    kept = surviving_fraction(out, mesh, 1e-6 * L)
    assert kept <= SURVIVING_BOUND
    collapsed = _collapse(mesh, out.n_faces, quality=QUALITY, keep_normals=True)
    assert surviving_fraction(collapsed, mesh, 1e-6 * L) > kept


def test_relaxation_moves_vertices_along_the_surface_and_keeps_the_connectivity():
    from specdesc.perturbations.downsample import _collapse
    from specdesc.perturbations.remesh import relax_onto

    sphere = icosphere(5)
    coarse = _collapse(sphere, 2000, quality=1.0, keep_normals=True)
    out = relax_onto(coarse, sphere)
    assert np.array_equal(out.faces, coarse.faces) and out.n_verts == coarse.n_verts
    moved = np.linalg.norm(out.verts - coarse.verts, axis=1)
    L = float(np.mean(np.linalg.norm(coarse.verts[coarse.edges[:, 0]] - coarse.verts[coarse.edges[:, 1]], axis=1)))
    assert np.median(moved) > 0.01 * L  # the vertices move ...
    r0, r1 = np.linalg.norm(coarse.verts, axis=1), np.linalg.norm(out.verts, axis=1)
    assert np.abs(r1 - r0).max() < 0.01 * L  # ... along the surface, each at the height it had
    e = out.edges
    spread = lambda m: np.std(np.linalg.norm(m.verts[e[:, 0]] - m.verts[e[:, 1]], axis=1)) / L
    assert spread(out) < spread(coarse)  # and the edges become more even


def test_relaxation_glides_boundary_vertices_along_the_boundary():
    from specdesc.perturbations.downsample import _collapse
    from specdesc.perturbations.remesh import relax_onto

    sphere = icosphere(5)
    cap = sphere.select_faces(sphere.verts[sphere.triangles].mean(axis=1)[:, 2] > 0.0)
    cap = cap.submesh_vertices(cap.referenced())[0]
    coarse = _collapse(cap, 1500, quality=1.0, keep_normals=True)
    out = relax_onto(coarse, cap)
    from specdesc.mesh.core import edge_use

    sides, inv, counts = edge_use(coarse.triangles, coarse.n_verts)
    rim = np.unique(sides[counts[inv] == 1])
    assert len(rim) > 20
    in_sides, in_inv, in_counts = edge_use(cap.triangles, cap.n_verts)
    in_rim = cap.verts[np.unique(in_sides[in_counts[in_inv] == 1])]
    top = lambda v: np.abs(v[:, 2] - in_rim[:, 2].mean()).max()
    assert top(out.verts[rim]) <= top(in_rim) + 1e-12  # still on the input's rim (a polyline near z = 0)
    assert np.linalg.norm(out.verts[rim] - coarse.verts[rim], axis=1).max() > 0  # and moved along it


def test_midpoint_subdivision_keeps_the_surface():
    from specdesc.perturbations.remesh import midpoint_subdivide

    m = blob(2, seed=1)
    s = midpoint_subdivide(m)
    assert s.n_faces == 4 * m.n_faces and s.n_verts == m.n_verts + len(m.edges)
    assert s.is_closed() and s.area == pytest.approx(m.area, rel=1e-12) and s.volume() == pytest.approx(m.volume())
    # (pymeshlab measures in single precision: 2e-7 of the diagonal is its round-off)
    assert hausdorff_to(s, m) < 1e-5 * m.bbox_diagonal and np.array_equal(s.verts[: m.n_verts], m.verts)


def test_remesh_ignores_the_input_resolution_and_is_deterministic():
    coarse, fine = icosphere(3), icosphere(5)
    a, b = remesh(coarse, strength=5), remesh(fine, strength=5)
    assert abs(a.n_verts - b.n_verts) < 0.15 * b.n_verts  # 642 and 10242 input vertices, about 710 out
    again = remesh(fine, strength=5, seed=99)
    assert np.array_equal(again.verts, b.verts) and np.array_equal(again.faces, b.faces)


def test_remesh_edge_length_override_and_two_components():
    m = two_spheres(gap=0.5)
    out = remesh(m, edge_length=0.05)
    assert out.components()[0] == 2
    L = 0.05 * np.sqrt(m.area)
    assert 0.8 <= out.n_verts / (2 * m.area / (np.sqrt(3) * L**2)) <= 1.25


def test_hausdorff_to_measures_an_offset():
    s = icosphere(3)
    big = Mesh(s.verts * 1.1, s.faces)
    assert hausdorff_to(big, s) == pytest.approx(0.1, abs=1e-6)  # every vertex 0.1 outside the inscribed mesh
    assert hausdorff_to(s, s) == pytest.approx(0.0, abs=1e-9)


# --- flips -----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("mesh", [icosphere(3), blob(3, seed=5), torus(32, 16)])
@pytest.mark.parametrize("strength", [1, 3, 5])
def test_flips_change_exactly_the_target_fraction_of_edges(mesh, strength):
    out = flips(mesh, strength=strength, seed=2)
    frac = (0.025, 0.05, 0.10, 0.15, 0.20)[strength - 1]
    e_in, e_out = _edge_keys(mesh), _edge_keys(out)
    assert len(e_out) == len(e_in)
    assert len(e_out - e_in) == round(frac * len(e_in))
    assert np.array_equal(out.verts, mesh.verts)
    assert out.is_closed() and (_edge_face_counts(out) == 2).all()
    assert _euler(out) == _euler(mesh)
    # orientation kept: every directed edge appears once, its reverse once
    t = out.triangles
    d = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    assert len({(int(a), int(b)) for a, b in d}) == len(d)
    assert np.all(out.triangle_areas() > 0)
    assert abs(out.area - mesh.area) < 0.05 * mesh.area


def test_flips_on_a_quad_mesh_triangulate_first():
    q = torus(16, 8, quads=True)
    out = flips(q, fraction=0.1, seed=0)
    assert out.is_triangular and np.array_equal(out.verts, q.verts)
    assert len(_edge_keys(out)) == 3 * q.n_verts  # triangulated torus: E = 3 V


def test_flips_seeded():
    m = blob(3, seed=1)
    a, b, c = flips(m, seed=7), flips(m, seed=7), flips(m, seed=8)
    assert np.array_equal(a.faces, b.faces)
    assert not np.array_equal(a.faces, c.faces)


def test_flips_refuse_an_unreachable_fraction():
    # independent flips use two faces each: at most F / 2 = E / 3 of the edges
    with pytest.raises(SpecdescError, match="only [0-9]+ independent edge flips"):
        flips(icosphere(3), fraction=0.4)


def test_flips_through_the_registry():
    m = icosphere(3)
    out = perturb(m, "flips", strength=2, seed=1)
    assert len(_edge_keys(out) - _edge_keys(m)) == round(0.05 * len(m.edges))
    assert np.array_equal(out.faces, flips(m, strength=2, seed=1).faces)


# --- topology --------------------------------------------------------------------------------------------


def test_weld_joins_two_close_spheres():
    m = two_spheres(gap=0.05)
    assert m.components()[0] == 2
    out = topology(m, strength=1, seed=0)
    assert out.components()[0] == 1
    assert out.n_verts == m.n_verts - 1
    assert _euler(out) == _euler(m) - 1
    assert len(out.edges) == len(m.edges) and out.n_faces == m.n_faces
    # the welded vertex sits in the gap, half-way between the spheres
    inside_gap = (out.verts[:, 0] > 1.005) & (out.verts[:, 0] < 1.045)
    assert inside_gap.sum() == 1 and np.linalg.norm(out.verts[inside_gap, 1:]) < 0.2


@pytest.mark.parametrize("k", [1, 2, 4])
def test_welds_on_a_stadium_tube(k):
    m = stadium_tube()
    out = topology(m, n_welds=k, seed=3)
    assert out.n_verts == m.n_verts - k
    assert _euler(out) == _euler(m) - k
    assert len(out.edges) == len(m.edges) and out.n_faces == m.n_faces
    assert out.components()[0] == 1
    # each weld vertex is where two faces' fans meet: it has twice a tube vertex's valence
    val = np.bincount(out.edges.ravel(), minlength=out.n_verts)
    assert (val >= 12).sum() == k and (val == 6).sum() == out.n_verts - k
    moved = out.verts[val >= 12]
    assert np.all(np.abs(moved[:, 1]) < 0.01)  # midpoints between the runs (y = -0.1 and 0.1)
    assert np.all(np.abs(moved[:, 0]) < 1.6)  # in the middle part, far from the bends


def test_topology_seeded():
    m = stadium_tube()
    a, b, c = topology(m, n_welds=2, seed=1), topology(m, n_welds=2, seed=1), topology(m, n_welds=2, seed=2)
    assert np.array_equal(a.verts, b.verts) and np.array_equal(a.faces, b.faces)
    assert not (np.array_equal(a.verts, c.verts) and np.array_equal(a.faces, c.faces))


def test_sphere_has_nothing_to_weld():
    with pytest.raises(SpecdescError, match="found 0 pairs"):
        topology(icosphere(3), strength=1)
    with pytest.raises(SpecdescError, match="found 1 pairs"):  # the spheres touch in one place only
        topology(two_spheres(gap=0.05), strength=2)
