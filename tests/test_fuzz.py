"""Fuzzing with hypothesis: readers given arbitrary, truncated or corrupted bytes fail only with the
package's error (or read), quickly; random small meshes give finite, symmetric, positive
semidefinite operators and finite descriptors."""

from pathlib import Path

import numpy as np
import scipy.linalg as sla
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import specdesc
from specdesc import Mesh, SpecdescError
from specdesc.mesh.clean import clean_mesh
from specdesc.operators import OPERATORS, get_operator

BAD = Path(__file__).resolve().parent / "data" / "bad"
SEEDS = {name: (BAD / name).read_bytes() for name in
         ("quads.off", "mixed_polygons.off", "textured.obj", "binary_little_endian.ply", "binary_big_endian.ply",
          "ply_text_named.off", "soup_binary.stl", "soup_ascii.stl")}
FUZZ = settings(max_examples=150, deadline=2000, suppress_health_check=[HealthCheck.function_scoped_fixture],
                derandomize=True)


def read_or_refuse(tmp_path, data: bytes, suffix: str):
    p = tmp_path / f"fuzz{suffix}"
    p.write_bytes(data)
    try:
        m = specdesc.read_mesh(p)
    except SpecdescError as exc:
        assert str(p) in str(exc)
        return None
    assert np.isfinite(m.verts).all() and m.n_faces > 0
    assert m.face_data.min() >= 0 and m.face_data.max() < m.n_verts
    return m


@FUZZ
@given(data=st.binary(max_size=600), suffix=st.sampled_from([".off", ".obj", ".ply", ".stl"]))
def test_arbitrary_bytes(tmp_path, data, suffix):
    read_or_refuse(tmp_path, data, suffix)


@FUZZ
@given(name=st.sampled_from(sorted(SEEDS)), cut=st.floats(0, 1), flips=st.lists(
    st.tuples(st.floats(0, 1, exclude_max=True), st.integers(0, 255)), max_size=6))
def test_truncated_and_corrupted_files(tmp_path, name, cut, flips):
    data = bytearray(SEEDS[name][: int(len(SEEDS[name]) * cut)])
    for where, byte in flips:
        if data:
            data[int(where * len(data))] = byte
    read_or_refuse(tmp_path, bytes(data), Path(name).suffix)


@st.composite
def small_meshes(draw):
    n = draw(st.integers(4, 30))
    pts = draw(st.lists(st.tuples(*[st.floats(-1, 1, allow_nan=False, width=32)] * 3), min_size=n, max_size=n))
    tris = draw(st.lists(st.lists(st.integers(0, n - 1), min_size=3, max_size=3, unique=True), min_size=2,
                         max_size=3 * n))
    return Mesh(np.array(pts, dtype=np.float64), tris, name="fuzz-mesh")


@settings(max_examples=60, deadline=5000, derandomize=True)
@given(mesh=small_meshes())
def test_operators_of_random_meshes_are_finite_symmetric_and_psd(mesh):
    for name in OPERATORS.names():
        op = get_operator(name)
        try:
            clean, _ = clean_mesh(mesh, drop_zero_area=op.drop_zero_area)
            A, B = op(clean)
        except SpecdescError:
            continue  # refused with the package's error: allowed (every face degenerate, say)
        A, B = A.toarray(), B.toarray()
        assert np.isfinite(A).all() and np.isfinite(B).all()
        scale = max(np.abs(A).max(), 1e-300)
        np.testing.assert_allclose(A, A.T, atol=1e-12 * scale)
        np.testing.assert_allclose(B, B.T, atol=1e-12 * max(np.abs(B).max(), 1e-300))
        assert sla.eigvalsh(A).min() >= -1e-9 * scale, name
        assert np.diag(B).min() > 0, name


@settings(max_examples=40, deadline=10000, derandomize=True)
@given(mesh=small_meshes())
def test_descriptors_of_random_meshes_are_finite_or_refused(mesh):
    for name in specdesc.DESCRIPTORS.names():
        try:
            x = specdesc.describe(mesh, name, cache=False, n_eigs=2, **({"n_coeffs": 2} if name == "cshapedna" else {}))
        except SpecdescError:
            continue
        assert np.isfinite(x).all(), (name, x)


def test_the_fuzzers_see_readable_files_too(tmp_path):
    """The seeds themselves read (so the corruption tests start from valid files)."""
    for name, data in SEEDS.items():
        assert read_or_refuse(tmp_path, data, Path(name).suffix) is not None, name
