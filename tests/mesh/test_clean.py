import numpy as np

from specdesc import Mesh, clean_mesh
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


def test_clean_mesh_is_identity_on_clean_input():
    m = icosphere(2)
    out, rep = clean_mesh(m, drop_zero_area=True)
    assert out is m and not rep.changed and rep.messages() == []


def test_components_counted():
    m = disjoint_union(icosphere(1), icosphere(1), icosphere(1))
    _, rep = clean_mesh(m)
    assert rep.n_components == 3
