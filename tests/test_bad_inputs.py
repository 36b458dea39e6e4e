"""The bad-input corpus (tests/data/bad/, made by make_corpus.py there): every file's expected
outcome, through the Python API, the command line and a folder-dataset run mixed with good meshes.

An outcome is either an error, whose message must name the file and hold the fault, or a
description, whose spectrum's cleaning report must say what cleaning did.
"""

import csv
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import specdesc
from specdesc import SpecdescError
from specdesc.mesh.shapes import blob

ROOT = Path(__file__).resolve().parents[1]
BAD = ROOT / "tests" / "data" / "bad"
SMALL = {"n_eigs": 2}  # the corpus meshes have 3 to 12 vertices

#: file -> (descriptor, parameters, "error" and a fault pattern | "ok" and the cleaning report's counts)
CASES = {
    "empty.off": ("lesi", SMALL, "error", "empty file"),
    "header_only.off": ("lesi", SMALL, "error", "truncated: no vertex/face counts"),
    "truncated.off": ("lesi", SMALL, "error", "truncated: header declares 8 faces, file has 3 face lines"),
    "index_out_of_range.off": ("lesi", SMALL, "error", r"face 7 has vertex index 9 out of range \[0, 5\]"),
    "negative_index.off": ("lesi", SMALL, "error", r"face 7 has vertex index -1 out of range"),
    "nan.off": ("lesi", SMALL, "error", "1 vertices have NaN or infinite coordinates"),
    "inf.obj": ("lesi", SMALL, "error", r"NaN or infinite coordinates \(first: vertex 5"),
    "isolated_vertex.off": ("lesi", SMALL, "ok", {"unreferenced_verts": 1, "n_verts": 6}),
    "duplicate_faces.off": ("lesi", SMALL, "ok", {"duplicate_faces": 1, "n_faces": 8}),
    "repeated_index.off": ("lesi", SMALL, "ok", {"repeated_index_faces": 1, "n_faces": 8}),
    "zero_area_face.off": ("shapedna", SMALL, "ok", {"zero_area_faces": 1, "unreferenced_verts": 1}),
    "collinear.off": ("shapedna", SMALL, "error", "no valid face left after cleaning"),
    "single_triangle.off": ("lesi", SMALL, "ok", {"n_verts": 3, "n_faces": 1}),
    "nonmanifold_edge.off": ("lesi", SMALL, "ok", {"n_verts": 5, "n_faces": 3, "n_components": 1}),
    "two_components.off": ("lesi", SMALL, "ok", {"n_components": 2, "n_verts": 12}),
    "open_boundary.off": ("shapedna", SMALL, "ok", {"n_faces": 7, "n_components": 1}),
    "quads.off": ("lesi", SMALL, "ok", {"n_verts": 8, "n_faces": 6}),
    "mixed_polygons.off": ("lesi", SMALL, "ok", {"n_verts": 6, "n_faces": 6}),
    # a file without faces is a point cloud (read_shape); these are too small for a 10-NN graph
    "no_faces.off": ("lesi", SMALL, "error", "points: a 10-nearest-neighbour graph needs at least 11"),
    "no_faces.obj": ("lesi", SMALL, "error", "points: a 10-nearest-neighbour graph needs at least 11"),
    "no_faces.ply": ("lesi", SMALL, "error", "points: a 10-nearest-neighbour graph needs at least 11"),
    "textured.obj": ("lesi", SMALL, "ok", {"n_verts": 6, "n_faces": 8}),
    "binary_little_endian.ply": ("shapedna", SMALL, "ok", {"n_verts": 6, "n_faces": 8}),
    "binary_big_endian.ply": ("shapedna", SMALL, "ok", {"n_verts": 6, "n_faces": 8}),
    "off_text_named.obj": ("lesi", SMALL, "ok", {"n_verts": 6, "n_faces": 8}),
    "ply_text_named.off": ("lesi", SMALL, "ok", {"n_verts": 6, "n_faces": 8}),
    "not_a_mesh.off": ("lesi", SMALL, "error", "not an OFF file: line 1 starts with 'this'"),
    "unknown_format.fbx": ("lesi", SMALL, "error", r"unknown shape format '\.fbx'"),
    "scale_1e8.off": ("lesi", SMALL, "ok", {"n_verts": 6}),
    "scale_1e-8.off": ("lesi", SMALL, "ok", {"n_verts": 6}),
    "too_few_vertices.off": ("lesi", {}, "error", r"asked for 33 nonzero eigenvalues \(\+1 zero modes\), but the "
                                                  r"mesh has only 4 vertices"),
    "soup_binary.stl": ("shapedna", SMALL, "ok", {"welded_verts": 18, "n_verts": 6, "n_components": 1}),
    "soup_ascii.stl": ("shapedna", SMALL, "ok", {"welded_verts": 18, "n_verts": 6, "n_components": 1}),
    "utf8_bom.off": ("lesi", SMALL, "ok", {"n_verts": 6}),
    "latin1_comment.off": ("lesi", SMALL, "ok", {"n_verts": 6}),
    "more_faces_than_declared.off": ("lesi", SMALL, "error", "declares 6 vertices and 7 faces, but 1 more lines"),
    "binary_off.off": ("lesi", SMALL, "error", "binary OFF is not supported"),
    "a_directory.off": ("lesi", SMALL, "error", "not a regular file"),
    "missing.off": ("lesi", SMALL, "error", "file not found"),
    # point clouds
    "cloud.xyz": ("lesi", SMALL, "ok", {"kind": "pointcloud", "n_verts": 14, "n_faces": 0, "n_components": 1}),
    "cloud_normals.xyz": ("lesi", SMALL, "ok", {"kind": "pointcloud", "n_verts": 14}),
    "cloud_count.pts": ("lesi", SMALL, "ok", {"kind": "pointcloud", "n_verts": 14}),
    "cloud_commas.txt": ("lesi", SMALL, "ok", {"kind": "pointcloud", "n_verts": 14}),
    "cloud_duplicates.xyz": ("lesi", SMALL, "ok", {"duplicate_points": 3, "n_verts_in": 17, "n_verts": 14}),
    "cloud_vertices_only.ply": ("lesi", SMALL, "ok", {"kind": "pointcloud", "n_verts": 14}),
    "cloud_no_faces.off": ("lesi", SMALL, "ok", {"kind": "pointcloud", "n_verts": 14}),
    "cloud_ragged.xyz": ("lesi", SMALL, "error", "line 4: 2 columns, the first point line has 3"),
    "cloud_not_numbers.xyz": ("lesi", SMALL, "error", "line 4: not numbers: '1.0 two 3.0'"),
    "cloud_nan.xyz": ("lesi", SMALL, "error", r"1 points have NaN or infinite coordinates \(first: point 13"),
    "cloud_five_columns.xyz": ("lesi", SMALL, "error", r"expected 3 or 6 columns \(x y z \[nx ny nz\]\), got 5"),
    "cloud_wrong_count.pts": ("lesi", SMALL, "error", "declares 20 points, the file has 14 point lines"),
    "cloud_collinear.xyz": ("shapedna", {"n_eigs": 2, "operator": "robust"}, "error",
                            "collinear: a line has no tangent plane"),
    "cloud_too_few.xyz": ("shapedna", {"n_eigs": 2, "operator": "robust"}, "error",
                          "5 points: the robust point-cloud Laplacian with n_neighbors=30 needs at least 31"),
    # the second trial's findings (issue 22)
    "huge_index.off": ("lesi", SMALL, "error", r"line 16: face 7 has vertex index 99999999999999999999 out of range"),
    "tristrips.ply": ("shapedna", SMALL, "ok", {"n_verts": 4, "n_faces": 2}),
    "lines_only.obj": ("lesi", SMALL, "error", r"2 polyline \(l\) elements but no faces"),
    "edges_only.ply": ("lesi", SMALL, "error", "2 edges but no faces"),
    "obj_index_back.obj": ("lesi", SMALL, "error", "line 5: face index -5 counts back past the first vertex: 3 vertices"),
    "obj_index_beyond.obj": ("lesi", SMALL, "error", "line 5: face index 7 out of range: the file defines 3 vertices"),
    "gzipped.off.gz": ("shapedna", SMALL, "ok", {"n_verts": 6, "n_faces": 8}),
    "gzip_named.off": ("lesi", SMALL, "ok", {"n_verts": 6, "n_faces": 8}),
    "many_components.off": ("lesi", SMALL, "error", r"70 connected components: .* at most 64 .*largest_component"),
    "sliver.off": ("shapedna", SMALL, "ok", {"n_verts": 7, "n_faces": 10, "zero_area_faces": 0}),
    "scale_1e-160.off": ("lesi", SMALL, "ok", {"n_verts": 6, "n_faces": 8}),
    "scale_1e150.off": ("shapedna", SMALL, "ok", {"n_verts": 6, "n_faces": 8}),
    "scale_1e200.off": ("shapedna", SMALL, "error", r"extent is 2e\+200: .*beyond double precision"),
    "intersecting.off": ("shapedna", SMALL, "ok", {"n_components": 2, "n_verts": 12}),
    "inverted.off": ("shapedna", SMALL, "ok", {"n_verts": 6, "n_faces": 8}),
}
#: the solid's spectrum (operator "volume") of surfaces that do not bound a solid cleanly: (file, mesher) ->
#: "ok" (the solid's volume within the range given) or an error pattern
SOLID = {"n_eigs": 2, "operator": "volume", "operator_params": {"edge_length": 0.2}}
VOLUME_CASES = {
    ("open_boundary.off", "lattice"): ("ok", (1.1, 1.34)),  # filled across the missing face (4/3 less rounded edges)
    ("open_boundary.off", "tetgen"): ("error", r"does not bound a solid: 3 open boundary edges \(the surface has "
                                                r"holes\); use mesher='lattice' \(the default\)"),
    ("intersecting.off", "lattice"): ("ok", (4 / 3 + 0.5, 8 / 3 - 0.1)),  # the union: more than one, less than two
    ("intersecting.off", "tetgen"): ("error", r"intersecting itself; use mesher='lattice'"),
    ("inverted.off", "lattice"): ("ok", (1.1, 1.34)),  # turned outward: the octahedron's solid
}
#: dataset folders (tests/data/bad/folders/<case>): case -> ("ok", {record name: class}) | ("error", pattern)
FOLDERS = {
    "same_stem": ("ok", {"blob1.off": "blob", "blob1.ply": "cube"}),
    "same_stem_subfolders": ("ok", {"a/s0.off": "a", "a/s0.ply": "a", "b/s1.off": "b"}),
    "listed_twice": ("error", r"x.off is listed twice, on lines 2 and 4 \(classes 'a' and 'b'\)"),
    "labels_bom": ("ok", {"x.off": "a", "y.off": "b"}),
    "hidden_folder": ("ok", {"a/x.off": "a", "b/y.off": "b"}),
}
OPERATOR = {"lesi": "graph", "shapedna": "cotangent"}


def test_the_corpus_is_what_make_corpus_writes(tmp_path):
    """The committed files are the generator's output (so the table describes them)."""
    sys.path.insert(0, str(BAD))
    try:
        import make_corpus
    finally:
        sys.path.remove(str(BAD))
    for name, content in {**make_corpus.corpus(), **make_corpus.folders()}.items():
        data = content.encode("utf-8") if isinstance(content, str) else content
        assert (BAD / name).read_bytes() == data, name
    on_disk = {p.name for p in BAD.iterdir() if p.name not in ("make_corpus.py", "__pycache__", "folders")}
    assert on_disk | {"missing.off"} == set(CASES)
    assert {p.name for p in (BAD / "folders").iterdir()} == set(FOLDERS)
    written = {str(p.relative_to(BAD)) for p in (BAD / "folders").rglob("*") if p.is_file()}
    assert written == set(make_corpus.folders())


@pytest.mark.parametrize("case", sorted(FOLDERS))
def test_dataset_folders(case):
    """Two files of one stem are two shapes, each with its own descriptor; a file listed twice is
    refused naming both lines; a BOM before the header is read; hidden folders are not classes."""
    from specdesc.pipeline import compute_features
    from specdesc.datasets import FolderDataset

    outcome, expect = FOLDERS[case]
    root = BAD / "folders" / case
    if outcome == "error":
        with pytest.raises(SpecdescError, match=expect) as ei:
            FolderDataset(root)
        assert str(root / "labels.csv") in str(ei.value)
        return
    ds = FolderDataset(root)
    assert {r.name: r.label for r in ds} == expect
    fs = compute_features(ds, [specdesc.build_descriptor("lesi", n_eigs=2)], cache=False)["lesi"]
    assert list(fs.names) == [r.name for r in ds] and fs.n_failed == 0
    for r, x in zip(ds, fs.X):  # each row is its own file's descriptor
        np.testing.assert_allclose(x, specdesc.describe(r.path, "lesi", n_eigs=2, cache=False), atol=1e-12)


@pytest.mark.parametrize("name", sorted(CASES))
def test_python_api(name):
    descriptor, params, outcome, expect = CASES[name]
    path = BAD / name
    if outcome == "error":
        with pytest.raises(SpecdescError) as ei:
            specdesc.describe(path, descriptor, cache=False, **params)
        assert str(path) in str(ei.value) and re.search(expect, str(ei.value)), str(ei.value)
        return
    x = specdesc.describe(path, descriptor, cache=False, **params)
    assert x.shape == (params.get("n_eigs", 33),) and np.isfinite(x).all()
    spec = specdesc.compute_spectrum(path, OPERATOR[descriptor], n_nonzero=2, cache=False)
    assert {k: spec.cleaning[k] for k in expect} == expect


@pytest.mark.parametrize("name,mesher", sorted(VOLUME_CASES))
def test_the_solid_of_a_surface_that_does_not_bound_one_cleanly(name, mesher):
    """Holes, self-intersections and inward faces: the lattice mesher (the default) fills them, TetGen refuses
    the first two in one line that names the file, the fault and the remedy."""
    pytest.importorskip("tetgen", reason="TetGen comes with the test extra")
    from specdesc.mesh.tetrahedralize import tetrahedralize

    outcome, expect = VOLUME_CASES[(name, mesher)]
    path = BAD / name
    params = {**SOLID, "operator_params": {**SOLID["operator_params"], "mesher": mesher}}
    if outcome == "error":
        with pytest.raises(SpecdescError) as ei:
            specdesc.describe(path, "shapedna", cache=False, **params)
        text = str(ei.value)
        assert str(path) in text and re.search(expect, text) and "\n" not in text, text
        return
    x = specdesc.describe(path, "shapedna", cache=False, **params)
    assert x.shape == (2,) and np.isfinite(x).all()
    solid = tetrahedralize(specdesc.read_mesh(path), mesher=mesher, edge_length=0.2, cache=False)
    assert expect[0] < solid.volume < expect[1], solid.volume
    if name == "inverted.off":  # the octahedron's own solid, the same descriptor
        np.testing.assert_allclose(x, specdesc.describe(BAD / "utf8_bom.off", "shapedna", cache=False, **params),
                                   rtol=1e-10)


def test_scale_is_only_a_scale():
    """1e8 and 1e-8 copies of the same octahedron: LESI equal, Shape-DNA scaled by s^-2."""
    ref = specdesc.describe(BAD / "utf8_bom.off", "shapedna", cache=False, n_eigs=5)
    for name, s in (("scale_1e8.off", 1e8), ("scale_1e-8.off", 1e-8)):
        np.testing.assert_allclose(specdesc.describe(BAD / name, "shapedna", cache=False, n_eigs=5), ref / s**2,
                                   rtol=1e-9)
        np.testing.assert_allclose(specdesc.describe(BAD / name, "lesi", cache=False, n_eigs=5),
                                   specdesc.describe(BAD / "utf8_bom.off", "lesi", cache=False, n_eigs=5), atol=1e-9)


def test_extreme_scales_are_solved_at_a_safe_one(caplog):
    """Issue 22, finding 14: a valid octahedron at 1e-160 or 1e150 was 'all faces are degenerate', and LESI
    (scale invariant) drifted 1.4e-4 at 1e-160. The solve runs on a copy scaled by a power of two."""
    ref = {d: specdesc.describe(BAD / "utf8_bom.off", d, cache=False, n_eigs=5) for d in ("lesi", "shapedna")}
    for name, s in (("scale_1e-160.off", 1e-160), ("scale_1e150.off", 1e150)):
        np.testing.assert_allclose(specdesc.describe(BAD / name, "lesi", cache=False, n_eigs=5), ref["lesi"],
                                   atol=1e-12)
    np.testing.assert_allclose(specdesc.describe(BAD / "scale_1e150.off", "shapedna", cache=False, n_eigs=5),
                               ref["shapedna"] / 1e300, rtol=1e-9)
    for name, what in (("scale_1e-160.off", "eigenvalues"), ("scale_1e200.off", "mass entries")):
        with pytest.raises(SpecdescError, match=f"extent is .*: at that scale its cotangent {what} .* beyond double "
                                                f"precision; scale the shape"):
            specdesc.describe(BAD / name, "shapedna", cache=False, n_eigs=5)
    # a power-of-two scale is exact: the scaled copy solved is the very mesh, bit for bit
    m = specdesc.read_mesh(BAD / "utf8_bom.off")
    tiny = m.with_verts(np.ldexp(m.verts, -400))
    assert np.array_equal(specdesc.describe(tiny, "lesi", cache=False, n_eigs=5),
                          specdesc.describe(m, "lesi", cache=False, n_eigs=5))
    np.testing.assert_array_equal(specdesc.compute_spectrum(tiny, "graph", k=4, cache=False).evals,
                                  specdesc.compute_spectrum(m, "graph", k=4, cache=False).evals)


def test_sliver_triangles_warn_and_name_the_robust_operator(caplog):
    """Issue 22, finding 17: slivers gave a 33rd cotangent eigenvalue of 7.6e13 without a word."""
    with caplog.at_level("WARNING"):
        specdesc.describe(BAD / "sliver.off", "shapedna", cache=False, n_eigs=3)
    assert "largest cotangent weight is" in caplog.text and "operator='robust'" in caplog.text
    caplog.clear()
    with caplog.at_level("WARNING"):
        specdesc.describe(BAD / "utf8_bom.off", "shapedna", cache=False, n_eigs=3)
        specdesc.describe(blob(3, seed=4), "shapedna", cache=False)
    assert "cotangent weight" not in caplog.text


def test_command_line_reports_every_file_and_describes_the_rest():
    for descriptor in ("lesi", "shapedna"):
        names = sorted(n for n, c in CASES.items() if c[0] == descriptor and c[1] == SMALL)
        r = subprocess.run([sys.executable, "-m", "specdesc", "describe", *[str(BAD / n) for n in names],
                            "-d", descriptor, "-p", "n_eigs=2", "--no-cache"], capture_output=True, text=True,
                           timeout=300)
        assert "Traceback" not in r.stderr, r.stderr[-3000:]
        errors = [n for n in names if CASES[n][2] == "error"]
        assert r.returncode == (2 if errors else 0)
        described = {Path(line.split("\t")[0]).name for line in r.stdout.splitlines()}
        assert described == {n for n in names if CASES[n][2] == "ok"}
        for n in errors:
            line = next(ln for ln in r.stderr.splitlines() if ln.startswith(f"specdesc: error: {BAD / n}:"))
            assert re.search(CASES[n][3], line), line


def test_a_folder_run_mixing_the_corpus_with_good_meshes(tmp_path):
    """Every bad file is reported in failures.csv with its stage and reason; the good meshes get
    exactly the rows a run without the corpus gives them (two worker processes)."""
    from hydra import compose, initialize_config_dir

    from experiments.runner import run

    names = sorted(n for n, c in CASES.items() if c[0] == "lesi" and c[1] == SMALL and n != "missing.off")
    mixed, clean = tmp_path / "mixed", tmp_path / "clean"
    rows = []
    for folder in (mixed, clean):
        folder.mkdir()
    for i in range(6):
        for folder in (mixed, clean):
            specdesc.write_mesh(blob(2, seed=100 + i), folder / f"good{i}.off")
        rows.append((f"good{i}.off", "good"))
    for n in names:
        dest = mixed / n
        if (BAD / n).is_dir():
            dest.mkdir()
        else:
            shutil.copy(BAD / n, dest)
        rows.append((n, "bad"))
    (mixed / "labels.csv").write_text("file,class\n" + "".join(f"{f},{c}\n" for f, c in rows))
    (clean / "labels.csv").write_text("file,class\n" + "".join(f"{f},{c}\n" for f, c in rows if c == "good"))

    def go(root, out):
        with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
            cfg = compose(config_name="config", overrides=[
                "dataset=folder", f"dataset.params.root={root}", "descriptor.params.n_eigs=2", "compute.n_jobs=2",
                "compute.prefetch=[]", "task.figures=false", f"paths.cache={tmp_path / 'cache'}"])
        return run(cfg, out)

    m = go(mixed, tmp_path / "out_mixed")
    errors = {n for n in names if CASES[n][2] == "error"}
    assert m["n_shapes"] == 6 + len(names) - len(errors) and m["n_failed"] == len(errors)
    with open(tmp_path / "out_mixed" / "failures.csv") as fh:
        failures = {Path(r["name"]).name: r for r in csv.DictReader(fh)}
    assert errors == set(failures)  # records are named by their file, suffix included
    for n in errors:
        f = failures[n]
        assert f["stage"] in ("load", "spectrum") and re.search(CASES[n][3], f["error"]), f
    go(clean, tmp_path / "out_clean")
    with np.load(tmp_path / "out_mixed" / "features.npz") as a, np.load(tmp_path / "out_clean" / "features.npz") as b:
        good = [i for i, nm in enumerate(a["names"]) if str(nm).startswith("good")]
        assert list(a["names"][good]) == list(b["names"])
        np.testing.assert_array_equal(a["X"][good], b["X"])


def test_a_run_in_which_every_shape_fails_exits_non_zero(tmp_path):
    """The trial's finding: such a run exited 0 with empty metrics."""
    for n in ("empty.off", "nan.off"):
        shutil.copy(BAD / n, tmp_path / n)
    (tmp_path / "labels.csv").write_text("file,class\nempty.off,a\nnan.off,b\n")
    r = subprocess.run([sys.executable, "run.py", "dataset=folder", f"dataset.params.root={tmp_path}",
                        f"paths.output={tmp_path / 'out'}", "compute.n_jobs=1"], cwd=ROOT, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode != 0
    assert "every one of the 2 shapes of folder failed for lesi" in r.stderr + r.stdout
    assert "empty file" in r.stderr + r.stdout
    assert not list((tmp_path / "out").rglob("metrics.json")) or "NN" not in json.loads(
        next((tmp_path / "out").rglob("metrics.json")).read_text())
