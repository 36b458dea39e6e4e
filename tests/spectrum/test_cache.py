import numpy as np
import pytest

import specdesc
from specdesc.mesh.shapes import blob
from specdesc.spectrum import SpectrumCache, compute_spectrum


def test_cache_hit_serves_smaller_k_and_no_vectors(tmp_path, solves):
    m = blob(3, seed=11)
    cache = SpectrumCache(tmp_path)
    big = compute_spectrum(m, "cotangent", k=20, vectors=True, cache=cache)
    small = compute_spectrum(m, "cotangent", k=8, cache=cache)
    nz = compute_spectrum(m, "cotangent", n_nonzero=10, vectors=True, cache=cache)
    assert len(solves) == 1
    np.testing.assert_array_equal(small.evals, big.evals[:8])
    assert small.evecs is None and nz.evecs.shape == (m.n_verts, 11)
    np.testing.assert_array_equal(nz.evecs, big.evecs[:, :11])
    compute_spectrum(m, "cotangent", k=30, cache=cache)  # larger: recomputed and stored
    assert len(solves) == 2
    compute_spectrum(m, "cotangent", k=25, cache=cache)
    assert len(solves) == 2


def test_cache_key_separates_operators_params_and_meshes(tmp_path, solves):
    m = blob(3, seed=12)
    cache = SpectrumCache(tmp_path)
    compute_spectrum(m, "cotangent", k=6, cache=cache)
    compute_spectrum(m, "cotangent", k=6, cache=cache, mass="barycentric")
    compute_spectrum(m, "graph", k=6, cache=cache)
    compute_spectrum(m.with_verts(m.verts * 1.5), "graph", k=6, cache=cache)
    assert len(solves) == 4
    compute_spectrum(m, "cotangent", k=6, cache=cache, mass="voronoi")  # default spelled out: same key
    assert len(solves) == 4


def test_writes_are_atomic_and_corrupt_entries_ignored(tmp_path, solves):
    m = blob(3, seed=13)
    cache = SpectrumCache(tmp_path)
    ref = compute_spectrum(m, "graph", k=6, cache=cache)
    files = list(tmp_path.rglob("*"))
    assert [f.name for f in files if f.is_file() and f.name.startswith(".tmp")] == []
    entry = next(f for f in files if f.suffix == ".npz")
    entry.write_bytes(entry.read_bytes()[:100])  # a torn write
    again = compute_spectrum(m, "graph", k=6, cache=cache)
    assert len(solves) == 2
    np.testing.assert_array_equal(again.evals, ref.evals)
    compute_spectrum(m, "graph", k=6, cache=cache)
    assert len(solves) == 2  # the rewritten entry is good


def test_interrupted_write_leaves_no_entry(tmp_path, monkeypatch):
    m = blob(3, seed=14)
    cache = SpectrumCache(tmp_path)
    spec = compute_spectrum(m, "graph", k=6, cache=False)

    def boom(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savez", boom)
    with pytest.raises(KeyboardInterrupt):
        cache.store("ab" * 32, spec)
    assert [f for f in tmp_path.rglob("*") if f.is_file()] == []
    assert cache.load("ab" * 32, k=6) is None


def test_default_cache_dir_follows_env(monkeypatch, tmp_path):
    monkeypatch.setenv("SPECDESC_CACHE", str(tmp_path))
    assert specdesc.SpectrumCache().root == tmp_path / "spectra"


def test_partial_eigenvectors_are_stored_and_served(tmp_path, solves):
    m = blob(3, seed=15)
    cache = SpectrumCache(tmp_path)
    s = compute_spectrum(m, "cotangent", n_nonzero=30, vectors=5, cache=cache)
    assert s.k == 31 and s.n_vectors == 6 and s.nonzero_vectors(5).shape == (m.n_verts, 5)
    with pytest.raises(specdesc.SpecdescError, match="holds 5 nonzero eigenvectors"):
        s.nonzero_vectors(6)
    hit = compute_spectrum(m, "cotangent", n_nonzero=12, vectors=3, cache=cache)
    assert len(solves) == 1 and hit.n_vectors == 4
    np.testing.assert_array_equal(hit.evecs, s.evecs[:, :4])
    compute_spectrum(m, "cotangent", n_nonzero=12, vectors=8, cache=cache)
    assert len(solves) == 2


def test_a_corrupt_entry_is_reported_once_in_one_line(tmp_path, caplog):
    """The trial's finding: each cache warning printed twice, with numpy's allow_pickle advice."""
    m = blob(2, seed=16)
    cache = SpectrumCache(tmp_path)
    compute_spectrum(m, "graph", k=4, cache=cache)
    entry = next(tmp_path.rglob("*.npz"))
    entry.write_bytes(b"garbage")
    with caplog.at_level("WARNING"):
        compute_spectrum(m, "graph", k=4, cache=cache)
    assert caplog.text.count("ignoring unreadable spectrum cache entry") == 1
    assert "allow_pickle" not in caplog.text and "not an .npz archive" in caplog.text
