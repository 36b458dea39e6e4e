"""Shared fixtures: an isolated spectrum cache, generated meshes, and the benchmark data.

Tests that need the licensed benchmark archives use the ``tosca_dir`` / ``shrec_dir`` fixtures,
which skip with the reason when ``SPECDESC_DATA`` does not point at them (CI sets it).
"""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile

import pytest

# An isolated cache for the whole run unless the caller chose one (CI does, inside the checkout); removed
# at exit, since it holds spectra and, with SPECDESC_DATA set, the unpacked benchmarks (0.4 GB)
if not os.environ.get("SPECDESC_CACHE"):
    os.environ["SPECDESC_CACHE"] = tempfile.mkdtemp(prefix="specdesc-test-cache-")
    atexit.register(shutil.rmtree, os.environ["SPECDESC_CACHE"], ignore_errors=True)

from specdesc.errors import SpecdescError  # noqa: E402
from specdesc.mesh.shapes import blob  # noqa: E402


def _benchmark(name: str):
    from specdesc.datasets import benchmark_dir, data_root

    root = data_root()
    if root is None:
        pytest.skip(f"benchmark {name} not available: SPECDESC_DATA is not set")
    try:
        return benchmark_dir(name)
    except SpecdescError as exc:
        pytest.skip(f"benchmark {name} not available: {exc}")


@pytest.fixture(scope="session")
def tosca_dir():
    return _benchmark("tosca_hires")


@pytest.fixture(scope="session")
def shrec_dir():
    return _benchmark("shrec07_watertight")


@pytest.fixture(scope="session")
def small_blob():
    """642 vertices, closed, asymmetric: the dense-solver path."""
    return blob(3, seed=1)


@pytest.fixture(scope="session")
def medium_blob():
    """2,562 vertices: the sparse shift-invert path."""
    return blob(4, seed=2)


@pytest.fixture
def scratch_descriptors():
    """Descriptors a test registers are unregistered afterwards."""
    from specdesc import DESCRIPTORS

    before = dict(DESCRIPTORS._items)
    yield DESCRIPTORS
    DESCRIPTORS._items.clear()
    DESCRIPTORS._items.update(before)


@pytest.fixture
def solves(monkeypatch):
    """Records ``(k, vectors)`` of every call into the eigen-backend."""
    from specdesc.spectrum import compute as compute_mod

    calls = []
    real = compute_mod.eigensolve

    def wrapped(A, B, k, **kw):
        calls.append((k, kw.get("vectors")))
        return real(A, B, k, **kw)

    monkeypatch.setattr(compute_mod, "eigensolve", wrapped)
    return calls
