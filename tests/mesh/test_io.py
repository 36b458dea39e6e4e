import numpy as np
import pytest

from specdesc import Mesh, SpecdescError, read_mesh, write_mesh
from specdesc.mesh.shapes import torus

QUAD_AND_TRIS = [[0, 1, 2, 3], [1, 4, 5], [1, 5, 2]]
VERTS = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0], [2, 1, 0]]


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_off_keeps_polygons_comments_and_colours(tmp_path):
    p = write(tmp_path, "m.off", "OFF\n# a comment\n6 3 0\n" + "\n".join(" ".join(map(str, v)) for v in VERTS)
              + "\n4 0 1 2 3  255 0 0\n3 1 4 5\n3 1 5 2 # trailing comment\n")
    m = read_mesh(p)
    assert m.n_verts == 6 and m.n_faces == 3
    assert [list(f) for f in m.faces] == QUAD_AND_TRIS
    assert m.name == str(p)


def test_off_counts_on_header_line(tmp_path):
    p = write(tmp_path, "m.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    assert read_mesh(p).faces.tolist() == [[0, 1, 2]]


@pytest.mark.parametrize("ext", [".off", ".ply", ".obj"])
def test_roundtrip_polygons(tmp_path, ext):
    m = Mesh(VERTS, QUAD_AND_TRIS)
    p = write_mesh(m, tmp_path / f"m{ext}")
    back = read_mesh(p)
    np.testing.assert_allclose(back.verts, m.verts)
    # meshio groups faces by size; compare as sets of faces
    assert sorted(map(tuple, back.faces)) == sorted(map(tuple, m.faces))
    assert sorted(map(tuple, back.edges)) == sorted(map(tuple, m.edges))


def test_obj_with_texture_indices(tmp_path):
    p = write(tmp_path, "m.obj", "".join(f"v {x} {y} {z}\n" for x, y, z in VERTS)
              + "vt 0 0\nf 1/1 2/1 3/1 4/1\nf 2 5 6\nf 2 6 3\n")
    assert [list(f) for f in read_mesh(p).faces] == QUAD_AND_TRIS


def test_obj_negative_indices(tmp_path):
    p = write(tmp_path, "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n")
    assert read_mesh(p).faces.tolist() == [[0, 1, 2]]


def test_quad_torus_roundtrip_off(tmp_path):
    m = torus(8, 6, quads=True)
    back = read_mesh(write_mesh(m, tmp_path / "t.off"))
    assert back == m.renamed(None) or np.array_equal(back.faces, m.faces)
    assert back.faces.shape == (48, 4)


BAD_FILES = {
    "truncated_verts.off": ("OFF\n4 1 0\n0 0 0\n1 0 0\n", "truncated"),
    "truncated_faces.off": ("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "truncated"),
    "nan.off": ("OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "NaN"),
    "inf.off": ("OFF\n3 1 0\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n", "NaN or infinite"),
    "index.off": ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "out of range"),
    "negative.off": ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "out of range"),
    "empty.off": ("", "empty"),
    "nofaces.off": ("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no faces"),
    "header.off": ("PLY\n3 1 0\n", "not an OFF file"),
    "short_face.off": ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "declares 3 vertices"),
    "text.off": ("OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "not numbers"),
    "broken.ply": ("ply\nformat ascii 1.0\nelement vertex 3\n", "cannot read PLY"),  # meshio hangs here
    "trunc_body.ply": ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                       "0 0 0\n1 0 0\n", "cannot read PLY"),
    "zero.obj": ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "start at 1"),
    "nofaces.obj": ("v 0 0 0\nv 1 0 0\n", "no faces"),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_files_raise_package_error_naming_file(tmp_path, name):
    text, fault = BAD_FILES[name]
    p = write(tmp_path, name, text)
    with pytest.raises(SpecdescError) as ei:
        read_mesh(p)
    assert str(p) in str(ei.value)
    assert fault in str(ei.value)


def test_missing_file_and_unknown_format(tmp_path):
    with pytest.raises(SpecdescError, match="file not found"):
        read_mesh(tmp_path / "nope.off")
    p = write(tmp_path, "m.fbx", "Kaydara FBX")
    with pytest.raises(SpecdescError, match=r"unknown mesh format '\.fbx'; supported: .off, .ply, .obj, .stl"):
        read_mesh(p)
