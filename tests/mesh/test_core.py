import pickle

import numpy as np
import pytest

from specdesc import Mesh, SpecdescError
from specdesc.mesh.shapes import icosphere, torus


def test_quad_edges_are_polygon_sides_only():
    m = Mesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2, 3]])
    assert m.edges.tolist() == [[0, 1], [0, 3], [1, 2], [2, 3]]  # 4 sides, no diagonal
    assert m.triangles.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert m.area == pytest.approx(1.0)


def test_mixed_polygons_triangulate_and_count():
    m = Mesh(np.random.default_rng(0).normal(size=(7, 3)), [[0, 1, 2, 3, 4], [0, 4, 5], [5, 4, 6, 1]])
    assert m.face_sizes.tolist() == [5, 3, 4]
    assert len(m.triangles) == 3 + 1 + 2
    assert isinstance(m.faces, tuple) and [len(f) for f in m.faces] == [5, 3, 4]


def test_torus_quad_edge_count():
    m = torus(10, 7, quads=True)
    assert len(m.edges) == 2 * 10 * 7  # a quad torus grid: E = 2F
    assert len(torus(10, 7).edges) == 3 * 10 * 7  # triangulated: each quad adds a diagonal


def test_immutable_and_picklable():
    m = icosphere(1)
    with pytest.raises(ValueError):
        m.verts[0, 0] = 5.0
    with pytest.raises(AttributeError):
        m.verts = np.zeros((3, 3))
    m2 = pickle.loads(pickle.dumps(m))
    assert m2 == m and m2.fingerprint() == m.fingerprint()
    moved = m.with_verts(m.verts * 2)
    assert moved.fingerprint() != m.fingerprint() and np.array_equal(m.verts, icosphere(1).verts)


def test_sphere_geometry():
    m = icosphere(5)
    assert m.n_verts == 10242
    assert m.is_closed()
    assert m.area == pytest.approx(4 * np.pi, rel=2e-3)
    assert m.volume() == pytest.approx(4 / 3 * np.pi, rel=3e-3)
    assert np.isnan(Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]).volume())


@pytest.mark.parametrize(
    "verts,faces,msg",
    [
        (np.zeros((3, 2)), [[0, 1, 2]], "shape"),
        ([[0, 0, 0], [1, 0, 0], [np.nan, 1, 0]], [[0, 1, 2]], "NaN"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]], "out of range"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.zeros((0, 3), int), "no faces"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1]], "at least 3"),
    ],
)
def test_constructor_validation_names_source(verts, faces, msg):
    with pytest.raises(SpecdescError, match=msg) as ei:
        Mesh(verts, faces, name="thing.off")
    assert "thing.off" in str(ei.value)
