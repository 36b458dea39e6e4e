"""Writes the bad-input corpus beside this file: small hand-made meshes and point clouds, each a fault
or an oddity.

    python tests/data/bad/make_corpus.py

The files are committed; this script says how each was made. The expected outcome of every file
is in tests/test_bad_inputs.py. None of them comes from a benchmark.
"""

from __future__ import annotations

import gzip
import struct
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

# an octahedron: 6 vertices, 8 triangles, closed
OCTA_V = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
OCTA_F = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]]
# a cube of 6 quads
CUBE_V = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
CUBE_F = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]


# 14 points of an ellipsoid (Fibonacci spiral), enough for the kNN graph's 10 neighbours
CLOUD = [[round(float(np.sqrt(1 - z * z) * np.cos(2.4 * i)), 6), round(float(np.sqrt(1 - z * z) * np.sin(2.4 * i)), 6),
          round(float(0.7 * z), 6)] for i, z in enumerate(np.linspace(-0.95, 0.95, 14))]


def xyz(points, normals=None, head="") -> str:
    rows = [p + (normals[i] if normals else []) for i, p in enumerate(points)]
    return head + "".join(" ".join(repr(float(c)) for c in r) + "\n" for r in rows)


def off(verts, faces, header="OFF", counts=None, comment=None) -> str:
    nv, nf = counts if counts is not None else (len(verts), len(faces))
    lines = [header] + ([comment] if comment else []) + [f"{nv} {nf} 0"]
    lines += [" ".join(repr(float(c)) for c in v) for v in verts]
    lines += [" ".join(map(str, [len(f), *f])) for f in faces]
    return "\n".join(lines) + "\n"


def obj(verts, faces, extra="") -> str:
    return extra + "".join(f"v {x} {y} {z}\n" for x, y, z in verts) + \
        "".join("f " + " ".join(str(i + 1) for i in f) + "\n" for f in faces)


def ply_binary(verts, faces, endian: str) -> bytes:
    fmt = "<" if endian == "little" else ">"
    head = (f"ply\nformat binary_{endian}_endian 1.0\nelement vertex {len(verts)}\nproperty float x\n"
            f"property float y\nproperty float z\nelement face {len(faces)}\n"
            f"property list uchar int vertex_indices\nend_header\n").encode()
    body = b"".join(struct.pack(fmt + "3f", *v) for v in verts)
    body += b"".join(struct.pack(fmt + "B", len(f)) + struct.pack(fmt + f"{len(f)}i", *f) for f in faces)
    return head + body


def stl_binary(verts, faces) -> bytes:
    v = np.asarray(verts, dtype=np.float32)
    out = b"binary stl written by make_corpus.py".ljust(80, b" ") + struct.pack("<I", len(faces))
    for f in faces:
        out += struct.pack("<3f", 0, 0, 0) + v[f].tobytes() + struct.pack("<H", 0)
    return out


def stl_ascii(verts, faces) -> str:
    out = ["solid octa"]
    for f in faces:
        out += ["  facet normal 0 0 0", "    outer loop"]
        out += [f"      vertex {verts[i][0]} {verts[i][1]} {verts[i][2]}" for i in f]
        out += ["    endloop", "  endfacet"]
    return "\n".join(out + ["endsolid octa"]) + "\n"


def corpus() -> dict[str, str | bytes]:
    two = OCTA_V + [[x + 5, y, z] for x, y, z in OCTA_V]
    return {
        "empty.off": "",
        "header_only.off": "OFF\n",
        "truncated.off": off(OCTA_V, OCTA_F[:3], counts=(6, 8)),
        "index_out_of_range.off": off(OCTA_V, OCTA_F[:-1] + [[0, 3, 9]]),
        "negative_index.off": off(OCTA_V, OCTA_F[:-1] + [[0, 3, -1]]),
        "nan.off": off(OCTA_V[:-1] + [[0, 0, float("nan")]], OCTA_F),
        "inf.obj": obj(OCTA_V[:-1] + [[0, 0, float("inf")]], OCTA_F),
        "isolated_vertex.off": off(OCTA_V + [[3, 3, 3]], OCTA_F),
        "duplicate_faces.off": off(OCTA_V, OCTA_F + [OCTA_F[0][::-1]]),
        "repeated_index.off": off(OCTA_V, OCTA_F + [[0, 0, 2]]),
        "zero_area_face.off": off(OCTA_V + [[0.5, 0.5, 0]], OCTA_F + [[0, 2, 6]]),
        "collinear.off": off([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]], [[0, 1, 2], [1, 2, 3]]),
        "single_triangle.off": off([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]),
        "nonmanifold_edge.off": off([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]],
                                    [[0, 1, 2], [1, 0, 3], [0, 1, 4]]),
        "two_components.off": off(two, OCTA_F + [[i + 6 for i in f] for f in OCTA_F]),
        "open_boundary.off": off(OCTA_V, OCTA_F[:-1]),
        "quads.off": off(CUBE_V, CUBE_F),
        "mixed_polygons.off": off([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 1.6, 0], [0.5, 0.5, 1]],
                                  [[0, 1, 2, 3], [3, 2, 4], [0, 1, 5], [1, 2, 5], [2, 3, 5], [3, 0, 5]]),
        "no_faces.off": off(OCTA_V, []),
        "no_faces.obj": obj(OCTA_V, []),
        "no_faces.ply": "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
        "textured.obj": "mtllib m.mtl\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\ng octa\nusemtl skin\n"
                        + "".join(f"v {x} {y} {z}\n" for x, y, z in OCTA_V)
                        + "".join("f " + " ".join(f"{i + 1}/{(i % 3) + 1}/1" for i in f) + "\n" for f in OCTA_F),
        "binary_little_endian.ply": ply_binary(OCTA_V, OCTA_F, "little"),
        "binary_big_endian.ply": ply_binary(OCTA_V, OCTA_F, "big"),
        "off_text_named.obj": off(OCTA_V, OCTA_F),
        "ply_text_named.off": "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 8\nproperty list uchar int vertex_indices\nend_header\n"
                              + "".join(f"{x} {y} {z}\n" for x, y, z in OCTA_V)
                              + "".join(f"3 {a} {b} {c}\n" for a, b, c in OCTA_F),
        "not_a_mesh.off": "this is a shopping list\neggs\nmilk\n",
        "unknown_format.fbx": "Kaydara FBX Binary\n",
        "scale_1e8.off": off([[1e8 * c for c in v] for v in OCTA_V], OCTA_F),
        "scale_1e-8.off": off([[1e-8 * c for c in v] for v in OCTA_V], OCTA_F),
        "too_few_vertices.off": off([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
                                    [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]),
        "soup_binary.stl": stl_binary(OCTA_V, OCTA_F),
        "soup_ascii.stl": stl_ascii(OCTA_V, OCTA_F),
        "utf8_bom.off": "\ufeff" + off(OCTA_V, OCTA_F),
        "latin1_comment.off": off(OCTA_V, OCTA_F, comment="# caf\xe9 (Latin-1)").encode("latin-1"),
        "more_faces_than_declared.off": off(OCTA_V, OCTA_F, counts=(6, 7)),
        "binary_off.off": b"OFF BINARY\n" + struct.pack(">3i", 6, 8, 0) + b"\x00" * 40,
        # point clouds
        "cloud.xyz": xyz(CLOUD, head="# x y z\n"),
        "cloud_normals.xyz": xyz(CLOUD, [[0.0, 0.0, 1.0]] * len(CLOUD)),
        "cloud_count.pts": f"{len(CLOUD)}\n" + xyz([p + [0.5] for p in CLOUD]),
        "cloud_commas.txt": "".join(",".join(map(str, p)) + "\n" for p in CLOUD),
        "cloud_duplicates.xyz": xyz(CLOUD + CLOUD[:3]),
        "cloud_vertices_only.ply": "ply\nformat ascii 1.0\nelement vertex 14\nproperty float x\nproperty float y\n"
                                   "property float z\nend_header\n" + xyz(CLOUD),
        "cloud_no_faces.off": off(CLOUD, []),
        "cloud_ragged.xyz": xyz(CLOUD[:3]) + "1.0 2.0\n",
        "cloud_not_numbers.xyz": xyz(CLOUD[:3]) + "1.0 two 3.0\n",
        "cloud_nan.xyz": xyz(CLOUD[:-1] + [[0.0, float("nan"), 0.0]]),
        "cloud_five_columns.xyz": xyz([p + [1.0, 2.0] for p in CLOUD]),
        "cloud_wrong_count.pts": "20\n" + xyz(CLOUD),
        "cloud_collinear.xyz": xyz([[float(i), 0.0, 0.0] for i in range(40)]),
        "cloud_too_few.xyz": xyz(CLOUD[:5]),
        # the second trial's findings
        "huge_index.off": off(OCTA_V, OCTA_F[:-1]).replace("6 7 0", "6 8 0", 1) + "3 0 1 99999999999999999999\n",
        "tristrips.ply": "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                         "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n"
                         "0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n4 0 1 2 3\n",
        "lines_only.obj": "".join(f"v {x} {y} {z}\n" for x, y, z in OCTA_V) + "l 1 2 3\nl 4 5 6\n",
        "edges_only.ply": "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement edge 2\nproperty int vertex1\nproperty int vertex2\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n0 1\n1 2\n",
        "obj_index_back.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf -1 -2 -5\n",
        "obj_index_beyond.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n",
        "gzipped.off.gz": gzip.compress(off(OCTA_V, OCTA_F).encode(), mtime=0),
        "gzip_named.off": gzip.compress(off(OCTA_V, OCTA_F).encode(), mtime=0),
        "many_components.off": off([[3.0 * i + dx, dy, 0.0] for i in range(70) for dx, dy in ((0, 0), (1, 0), (0, 1))],
                                   [[3 * i, 3 * i + 1, 3 * i + 2] for i in range(70)]),
        # the octahedron's face 0-2-4 split at a point 1e-7 off the midpoint of edge 0-2, towards 4, and the
        # sliver 0-2-6 (an angle of nearly 180 degrees at 6) closing the surface
        "sliver.off": off(OCTA_V + [[0.5 - 0.5e-7, 0.5 - 0.5e-7, 1e-7]], [f for f in OCTA_F if f != [0, 2, 4]]
                          + [[0, 6, 4], [6, 2, 4], [0, 2, 6]]),
        "scale_1e-160.off": off([[1e-160 * c for c in v] for v in OCTA_V], OCTA_F),
        "scale_1e150.off": off([[1e150 * c for c in v] for v in OCTA_V], OCTA_F),
        "scale_1e200.off": off([[1e200 * c for c in v] for v in OCTA_V], OCTA_F),
        # for the solid's mesher (issue 35): two octahedra that overlap (centres 1 apart) as one surface, which
        # intersects itself, and the octahedron with every face turned inward
        "intersecting.off": off(OCTA_V + [[x + 1, y, z] for x, y, z in OCTA_V], OCTA_F + [[i + 6 for i in f]
                                                                                         for f in OCTA_F]),
        "inverted.off": off(OCTA_V, [f[::-1] for f in OCTA_F]),
    }


def folders() -> dict[str, str | bytes]:
    """Dataset folders (``folders/<case>/...``): layouts a folder dataset must read right or refuse."""
    octa, cube = off(OCTA_V, OCTA_F), off(CUBE_V, CUBE_F)
    cube_ply = ("ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                "element face 6\nproperty list uchar int vertex_indices\nend_header\n"
                + "".join(f"{x} {y} {z}\n" for x, y, z in CUBE_V) + "".join(f"4 {a} {b} {c} {d}\n" for a, b, c, d in CUBE_F))
    return {
        # two files of one stem, listed with two classes: two shapes, not one named twice
        "folders/same_stem/labels.csv": "file,class\nblob1.off,blob\nblob1.ply,cube\n",
        "folders/same_stem/blob1.off": octa,
        "folders/same_stem/blob1.ply": cube_ply,
        # the same in the subfolder layout
        "folders/same_stem_subfolders/a/s0.off": octa,
        "folders/same_stem_subfolders/a/s0.ply": cube_ply,
        "folders/same_stem_subfolders/b/s1.off": cube,
        # one file listed twice (under two spellings, with two classes): refused, naming both lines
        "folders/listed_twice/labels.csv": "file,class\nx.off,a\ny.off,b\n./x.off,b\n",
        "folders/listed_twice/x.off": octa,
        "folders/listed_twice/y.off": cube,
        # Excel's "CSV UTF-8": a byte-order mark before the header
        "folders/labels_bom/labels.csv": "\ufefffile,class\nx.off,a\ny.off,b\n",
        "folders/labels_bom/x.off": octa,
        "folders/labels_bom/y.off": cube,
        # a notebook's checkpoint folder beside the class folders: not a class
        "folders/hidden_folder/a/x.off": octa,
        "folders/hidden_folder/b/y.off": cube,
        "folders/hidden_folder/.ipynb_checkpoints/x-checkpoint.off": octa,
    }


def main() -> None:
    for name, content in {**corpus(), **folders()}.items():
        data = content.encode("utf-8") if isinstance(content, str) else content
        (HERE / name).parent.mkdir(parents=True, exist_ok=True)
        (HERE / name).write_bytes(data)
    (HERE / "a_directory.off").mkdir(exist_ok=True)
    (HERE / "a_directory.off" / ".keep").write_text("a directory named like a mesh\n")


if __name__ == "__main__":
    main()
