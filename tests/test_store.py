"""The one on-disk store behind the spectrum cache and the perturbed-mesh cache."""

import logging

import numpy as np

from specdesc.datasets import Synthetic
from specdesc.datasets import PerturbedDataset
from specdesc.spectrum import SpectrumCache, compute_spectrum
from specdesc.mesh.shapes import blob
from specdesc.store import NpzStore, store_key


def test_entries_carry_their_key_and_corrupt_or_foreign_ones_are_misses(tmp_path, caplog):
    s = NpzStore(tmp_path, "thing")
    k1, k2 = store_key(1, a=1), store_key(1, a=2)
    assert k1 != k2 and k1 == store_key(1, a=1) and k1 != store_key(2, a=1)
    s.write(k1, {"note": "x"}, data=np.arange(3))
    assert s.read(k1, lambda meta, z: (meta["note"], z["data"].tolist())) == ("x", [0, 1, 2])
    assert s.read(k2, lambda meta, z: 1) is None  # absent
    s.path(k1).rename(s.path(k2).parent.mkdir(parents=True, exist_ok=True) or s.path(k2))
    with caplog.at_level(logging.WARNING):
        assert s.read(k2, lambda meta, z: 1) is None  # a file under the wrong name
    assert "another key" in caplog.text and caplog.text.count("ignoring") == 1
    s.path(k2).write_bytes(b"not a zip")
    assert s.read(k2, lambda meta, z: 1) is None
    assert "allow_pickle" not in caplog.text  # the reason in one line, not numpy's advice
    assert [p.name for p in tmp_path.rglob(".tmp*")] == []


def test_write_failure_is_logged_not_raised(tmp_path, caplog):
    blocker = tmp_path / "file"
    blocker.write_text("")
    s = NpzStore(blocker / "sub", "thing")  # a directory that cannot be made
    with caplog.at_level(logging.WARNING):
        for i in range(5):  # once per store, not once per entry (issue 22, finding 8)
            s.write(store_key(1, a=i), {}, data=np.zeros(2))
    assert caplog.text.count("cannot write to the thing store") == 1
    assert "SPECDESC_CACHE" in caplog.text


def test_an_unwritable_cache_gives_a_clear_error_for_a_benchmark_archive(tmp_path, monkeypatch):
    """Issue 22, finding 8: a read-only cache gave a PermissionError traceback for a benchmark dataset."""
    import tarfile

    import pytest

    from specdesc import SpecdescError
    from specdesc.datasets import benchmark_dir

    data = tmp_path / "data"
    data.mkdir()
    with tarfile.open(data / "toy.tar.xz", "w:xz") as tf:
        src = tmp_path / "toy"
        src.mkdir()
        (src / "labels.csv").write_text("file,class\n")
        tf.add(src, arcname="toy")
    blocker = tmp_path / "cache"
    blocker.write_text("")  # the cache root is a file: nothing can be made under it (as root, too)
    monkeypatch.setenv("SPECDESC_CACHE", str(blocker))
    with pytest.raises(SpecdescError, match="cannot unpack toy.tar.xz into the cache .* set SPECDESC_CACHE"):
        benchmark_dir("toy", data)


def test_spectra_and_perturbed_meshes_share_the_store_layout(tmp_path):
    m = blob(2, seed=5)
    compute_spectrum(m, "graph", k=5, cache=SpectrumCache(tmp_path / "spectra"))
    pds = PerturbedDataset(Synthetic(n_classes=1, per_class=1), "noise", {"level": 0.01}, cache=tmp_path / "meshes",
                           keep=True)
    pds.load(pds.records()[0])
    for sub in ("spectra", "meshes"):
        (entry,) = list((tmp_path / sub).rglob("*.npz"))
        assert entry.parent.name == entry.stem[:2] and len(entry.stem) == 64  # sharded by key
        with np.load(entry) as z:
            assert "meta" in z.files
