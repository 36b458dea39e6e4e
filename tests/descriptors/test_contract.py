"""One contract test per property, parametrized over every registered descriptor."""

import pickle
from pathlib import Path

import numpy as np
import pytest
import yaml

import specdesc
from specdesc import DESCRIPTORS, Mesh, SpecdescError, describe, describe_many
from specdesc.mesh.shapes import icosphere

from conftest import random_rotation

NAMES = DESCRIPTORS.names()
CONF = Path(__file__).resolve().parents[2] / "conf" / "descriptor"


def test_the_five_paper_descriptors_are_registered():
    assert {"lesi", "shapedna", "shapedna_normalized", "cshapedna", "gps"} <= set(NAMES)


@pytest.fixture(scope="module")
def reference(small_blob):
    return describe_many(small_blob, NAMES, cache=False)


@pytest.mark.parametrize("name", NAMES)
def test_finite_and_1d(name, reference):
    x = reference[name]
    assert x.ndim == 1 and x.size > 0 and np.isfinite(x).all()


@pytest.mark.parametrize("name", NAMES)
def test_invariant_to_rigid_motion(name, small_blob, reference):
    R = random_rotation(1)
    moved = small_blob.with_verts(small_blob.verts @ R.T + np.array([3.0, -2.0, 0.5]))
    x = describe(moved, name, cache=False)
    tol = DESCRIPTORS.get(name).rtol
    np.testing.assert_allclose(x, reference[name], rtol=tol, atol=tol * np.abs(reference[name]).max())


@pytest.mark.parametrize("name", NAMES)
def test_invariant_to_vertex_renumbering(name, small_blob, reference):
    perm = np.random.default_rng(2).permutation(small_blob.n_verts)
    inv = np.argsort(perm)
    faces = inv[np.asarray(small_blob.faces)][:, [1, 2, 0]]  # renumber and rotate each face
    faces = faces[np.random.default_rng(3).permutation(len(faces))]
    m = Mesh(small_blob.verts[perm], faces)
    x = describe(m, name, cache=False)
    tol = DESCRIPTORS.get(name).rtol
    np.testing.assert_allclose(x, reference[name], rtol=tol, atol=tol * np.abs(reference[name]).max())


@pytest.mark.parametrize("name", NAMES)
def test_deterministic(name, medium_blob):
    a = describe(medium_blob, name, cache=False)
    b = describe(medium_blob, name, cache=False)
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("name", NAMES)
def test_picklable(name, small_blob, reference):
    d = DESCRIPTORS.build(name)
    d2 = pickle.loads(pickle.dumps(d))
    assert d2 == d and d2.get_params() == d.get_params()
    spec = specdesc.compute_spectrum(small_blob, d.operator, n_nonzero=d.n_eigs_required(),
                                     vectors=d.needs_vectors, cache=False, **d.operator_params())
    np.testing.assert_array_equal(d2(pickle.loads(pickle.dumps(spec))), d(spec))
    np.testing.assert_allclose(d(spec), reference[name], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("name", NAMES)
def test_too_many_eigenvalues_is_a_clear_error(name):
    tiny = icosphere(0)  # 12 vertices
    tiny = tiny.renamed("tiny.off")
    with pytest.raises(SpecdescError) as ei:
        describe(tiny, name, cache=False, n_eigs=40, **({"n_coeffs": 5} if name == "cshapedna" else {}))
    msg = str(ei.value)
    assert "tiny.off" in msg and "12 vertices" in msg and "40" in msg


@pytest.mark.parametrize("name", NAMES)
def test_constructor_stores_params_verbatim_and_yaml_states_defaults(name):
    cls = DESCRIPTORS.get(name)
    d = cls()
    assert d.get_params() == cls.defaults()
    assert all(v is not inspect_empty for v in cls.defaults().values()), "every parameter has a default"
    conf = yaml.safe_load((CONF / f"{name}.yaml").read_text())
    assert conf["name"] == name
    assert conf["params"] == cls.defaults()


@pytest.mark.parametrize("name", NAMES)
def test_invalid_parameters_rejected(name, small_blob):
    with pytest.raises(SpecdescError):
        describe(small_blob, name, cache=False, n_eigs=0)
    with pytest.raises(SpecdescError, match="no parameter"):
        describe(small_blob, name, cache=False, not_a_param=1)


@pytest.mark.parametrize("name", NAMES)
def test_docstring_cites_a_paper(name):
    doc = DESCRIPTORS.get(name).__doc__
    assert "References" in doc and "Parameters" in doc


import inspect as _inspect  # noqa: E402

inspect_empty = _inspect.Parameter.empty
