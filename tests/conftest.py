"""Shared fixtures: an isolated spectrum cache, generated meshes, and the benchmark data.

Tests that need the licensed benchmark archives use the ``tosca_dir`` / ``shrec_dir`` fixtures,
which skip with the reason when ``SPECDESC_DATA`` does not point at them (CI sets it).
"""

from __future__ import annotations

import os
import tempfile

import numpy as np
import pytest

# An isolated cache for the whole run unless the caller chose one (CI does, inside the checkout).
if not os.environ.get("SPECDESC_CACHE"):
    os.environ["SPECDESC_CACHE"] = tempfile.mkdtemp(prefix="specdesc-test-cache-")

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


def random_rotation(seed: int) -> np.ndarray:
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q
