"""The feature cache and the spectrum storage policy: a rerun reads features, never stale ones."""

from __future__ import annotations

import numpy as np
import pytest

import specdesc
from specdesc.pipeline import compute_features
from specdesc.caches import entries, estimate_bytes, parse_age, parse_size, prune, summary, vertex_count_estimate
from specdesc.datasets import Synthetic, build_dataset
from specdesc.datasets.base import Dataset, ShapeRecord
from specdesc.datasets.transformed import PerturbedDataset
from specdesc.errors import SpecdescError
from specdesc.mesh.io import write_mesh
from specdesc.mesh.shapes import icosphere
from specdesc.spectrum.cache import SpectrumCache
from specdesc.spectrum.compute import solve_counts


def _caches(tmp_path):
    return {"cache": SpectrumCache(tmp_path / "spectra"), "feature_cache": tmp_path / "features"}


def _no_load(monkeypatch, cls=Synthetic):
    def refuse(self, record):
        raise AssertionError(f"{record.name} was read, though its features are cached")

    monkeypatch.setattr(cls, "load", refuse)


def test_a_rerun_reads_no_shape_and_gives_the_same_bits(tmp_path, monkeypatch):
    ds = Synthetic(n_classes=2, per_class=2)
    first = compute_features(ds, ["lesi", "shapedna"], **_caches(tmp_path))
    _no_load(monkeypatch)
    again = compute_features(ds, ["lesi", "shapedna"], **_caches(tmp_path))
    for name in ("lesi", "shapedna"):
        assert np.array_equal(first[name].X, again[name].X)
        assert list(first[name].names) == list(again[name].names)


def test_a_new_descriptor_row_computes_only_that_row(tmp_path, monkeypatch):
    ds = Synthetic(n_classes=2, per_class=2)
    compute_features(ds, ["lesi"], **_caches(tmp_path))
    import specdesc.pipeline as pl

    seen = []
    real = pl.describe_shape

    def spy(dataset, record, items, **kw):
        seen.append([label for label, _ in items])
        return real(dataset, record, items, **kw)

    monkeypatch.setattr(pl, "describe_shape", spy)
    out = compute_features(ds, ["lesi", "hks"], **_caches(tmp_path))
    assert seen == [["hks"]] * len(ds)
    assert out["hks"].n_shapes == len(ds) and out["lesi"].n_shapes == len(ds)


def test_other_parameters_other_code_or_no_cache_recompute(tmp_path, monkeypatch):
    ds = Synthetic(n_classes=1, per_class=2)
    a = compute_features(ds, {"x": specdesc.build_descriptor("lesi", n_eigs=10)}, **_caches(tmp_path))["x"]
    b = compute_features(ds, {"x": specdesc.build_descriptor("lesi", n_eigs=12)}, **_caches(tmp_path))["x"]
    assert a.X.shape[1] == 10 and b.X.shape[1] == 12  # a parameter is part of the key
    import specdesc.feature_cache as fc

    loads = []
    real = Synthetic.load
    monkeypatch.setattr(Synthetic, "load", lambda self, r: loads.append(r.name) or real(self, r))
    monkeypatch.setattr(fc, "package_digest", lambda: "another version of specdesc")
    compute_features(ds, {"x": specdesc.build_descriptor("lesi", n_eigs=10)}, **_caches(tmp_path))
    assert len(loads) == len(ds)  # the code changed: every feature is recomputed
    compute_features(ds, {"x": specdesc.build_descriptor("lesi", n_eigs=10)}, cache=False)
    assert len(loads) == 2 * len(ds)  # cache=False turns the feature cache off too


def test_a_changed_file_is_a_new_shape(tmp_path, monkeypatch):
    folder = tmp_path / "shapes"
    (folder / "a").mkdir(parents=True)
    write_mesh(icosphere(2), folder / "a" / "s.off")
    ds = build_dataset("folder", root=str(folder))
    x1 = compute_features(ds, ["shapedna"], **_caches(tmp_path))["shapedna"].X
    m = icosphere(2)
    write_mesh(m.with_verts(m.verts * [1.0, 1.0, 2.0]), folder / "a" / "s.off")  # same name, another shape
    x2 = compute_features(build_dataset("folder", root=str(folder)), ["shapedna"], **_caches(tmp_path))["shapedna"].X
    assert not np.allclose(x1, x2)


def test_a_dataset_that_loads_its_own_way_is_not_cached(tmp_path):
    class Own(Dataset):
        name = "own"

        def __init__(self):
            super().__init__()
            self._records = [ShapeRecord("s", "a", None)]
            self.n = 0

        def load(self, record):
            self.n += 1
            return icosphere(2)

    ds = Own()
    compute_features(ds, ["lesi"], n_jobs=1, **_caches(tmp_path))
    compute_features(ds, ["lesi"], n_jobs=1, **_caches(tmp_path))
    assert ds.n == 2 and ds.content_key(ds.records()[0]) is None


def test_failures_are_not_cached(tmp_path, monkeypatch):
    folder = tmp_path / "shapes"
    (folder / "a").mkdir(parents=True)
    write_mesh(icosphere(1), folder / "a" / "s.off")  # 42 vertices: too few for 50 eigenvalues
    ds = build_dataset("folder", root=str(folder))
    d = {"x": specdesc.build_descriptor("shapedna", n_eigs=50)}
    assert compute_features(ds, d, **_caches(tmp_path))["x"].n_failed == 1
    assert compute_features(ds, d, **_caches(tmp_path))["x"].n_failed == 1
    assert not entries(tmp_path, ("features",))


def test_transformed_shapes_keep_eigenvalues_not_eigenvectors(tmp_path):
    base = Synthetic(n_classes=1, per_class=2)
    compute_features(base, ["gps"], **_caches(tmp_path))
    noisy = PerturbedDataset(base, "noise", {"strength": 1}, cache=tmp_path / "meshes")
    assert noisy.store is None  # noise is redone, not kept
    compute_features(noisy, ["gps"], **_caches(tmp_path))
    kept = {}
    for e in entries(tmp_path, ("spectra",)):
        with np.load(e.path) as z:
            kept[e.dataset] = kept.get(e.dataset, set()) | {("evecs" in z.files, "mass" in z.files)}
    assert kept == {"synthetic": {(True, True)}, "synthetic+noise": {(False, False)}}  # no vectors, no mass
    # an eigenvalues-only entry serves the eigenvalue descriptors as a solve would, without solving
    for _ in range(2):
        before = solve_counts().get("cache", 0)
        served = compute_features(noisy, ["shapedna", "cshapedna"], cache=SpectrumCache(tmp_path / "spectra"),
                                  feature_cache=False)
    assert solve_counts().get("cache", 0) == before + len(noisy)  # the second time: one cached spectrum a shape
    fresh = compute_features(noisy, ["shapedna", "cshapedna"], cache=False)
    for name in ("shapedna", "cshapedna"):
        np.testing.assert_allclose(served[name].X, fresh[name].X, rtol=1e-9)
    # asked for, they are kept
    compute_features(noisy, ["gps"], keep_vectors=True, cache=SpectrumCache(tmp_path / "v"), feature_cache=False)
    files = list((tmp_path / "v").glob("*/*.npz"))
    assert len(files) == len(noisy) and all("evecs" in np.load(f).files for f in files)


def test_content_keys_of_transformed_shapes_differ_by_strength_and_seed():
    base = Synthetic(n_classes=1, per_class=2)
    r = base.records()[0]
    keys = {PerturbedDataset(base, "noise", {"strength": s}, seed=seed, cache=False).content_key(r)
            for s in (1, 2) for seed in (0, 1)}
    assert len(keys) == 4 and base.content_key(r) not in keys
    assert PerturbedDataset(base, "remesh", {"strength": 1}, cache=False).keep  # costly to redo: kept


def test_cache_summary_and_prune(tmp_path):
    ds = Synthetic(n_classes=2, per_class=2)
    compute_features(ds, ["lesi"], **_caches(tmp_path))
    rows = summary(entries(tmp_path))
    assert rows == [("spectra", "synthetic", 4, rows[0][3]), ("features", "synthetic", 4, rows[1][3])]
    total = sum(e.size for e in entries(tmp_path))
    gone = prune(tmp_path, max_size=total - 1, dry_run=True)
    assert len(gone) == 1 and len(entries(tmp_path)) == 8  # oldest first, just enough; a dry run keeps it
    assert len(prune(tmp_path, kinds=("features",))) == 4 and len(entries(tmp_path)) == 4
    assert prune(tmp_path, older_than=3600) == []
    assert parse_size("3G") == 3 * 1024 ** 3 and parse_size("500MB") == 500 * 1024 ** 2 and parse_age("2d") == 172800
    with pytest.raises(SpecdescError, match="as a size"):
        parse_size("lots")


def test_the_cache_command(tmp_path, capsys):
    from specdesc.__main__ import main

    compute_features(Synthetic(n_classes=1, per_class=2), ["lesi"], **_caches(tmp_path))
    assert main(["cache", "--root", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "spectra   synthetic" in out and "features  synthetic" in out and "4 entries" in out
    assert main(["cache", "prune", "--root", str(tmp_path)]) == 2  # nothing said to prune: refused
    assert main(["cache", "prune", "--root", str(tmp_path), "--kind", "spectra"]) == 0
    assert "removed 2 entries" in capsys.readouterr().out and len(entries(tmp_path)) == 2


def test_a_run_that_would_fill_the_disk_stops_before_it_starts(tmp_path, monkeypatch):
    folder = tmp_path / "shapes"
    (folder / "a").mkdir(parents=True)
    write_mesh(icosphere(3), folder / "a" / "s.off")
    assert vertex_count_estimate(folder / "a" / "s.off") == icosphere(3).n_verts
    ds = build_dataset("folder", root=str(folder))
    need = estimate_bytes(ds, [specdesc.build_descriptor("gps")])
    assert need > 8 * 17 * icosphere(3).n_verts  # 16 eigenvectors and the zero mode's, kept for a dataset's own shapes
    import shutil
    from collections import namedtuple

    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda p: usage(10 ** 9, 10 ** 9, need // 2))
    before = dict(solve_counts())
    with pytest.raises(SpecdescError, match=r"would add about .* but only .* is free there"):
        compute_features(ds, ["gps"], **_caches(tmp_path))
    assert solve_counts() == before  # nothing was solved


def test_cached_and_computed_rows_merge_in_worker_processes(tmp_path):
    ds = Synthetic(n_classes=2, per_class=2)
    compute_features(ds, ["lesi"], n_jobs=2, **_caches(tmp_path))
    out = compute_features(ds, ["lesi", "hks"], n_jobs=2, **_caches(tmp_path))
    ref = compute_features(ds, ["lesi", "hks"], n_jobs=1, cache=False)
    for name in ("lesi", "hks"):
        assert np.array_equal(out[name].X, ref[name].X) and list(out[name].names) == list(ref[name].names)
    assert len(entries(tmp_path, ("features",))) == 2 * len(ds)


def test_a_transformation_that_shrinks_the_shape_is_estimated_at_its_own_size(tmp_path):
    folder = tmp_path / "shapes"
    (folder / "a").mkdir(parents=True)
    write_mesh(icosphere(4), folder / "a" / "s.off")  # 2,562 vertices
    ds = build_dataset("folder", root=str(folder))
    d = [specdesc.build_descriptor("shapedna")]
    full = estimate_bytes(PerturbedDataset(ds, "noise", {"strength": 1}, cache=tmp_path / "m"), d)
    kept_full = estimate_bytes(PerturbedDataset(ds, "noise", {"strength": 1}, cache=tmp_path / "m", keep=True), d)
    small = estimate_bytes(PerturbedDataset(ds, "sampling", {"strength": 5}, cache=tmp_path / "m"), d)
    assert kept_full > full > small  # a kept mesh costs its vertices; 2.5% of them cost less still
    assert small < 0.1 * kept_full



def test_a_dry_run_prune_lists_what_would_go_and_an_unpacked_archive_in_use_is_kept(tmp_path, capsys,
                                                                                    monkeypatch):
    """Trial finding 10: ``cache prune --dry-run --max-size 1M`` said "would remove 184 entries" and then printed
    the whole cache; those 184 included the unpacked archive another run was reading."""
    import os
    import subprocess
    import sys

    from specdesc.__main__ import main

    compute_features(Synthetic(n_classes=1, per_class=2), ["lesi"], **_caches(tmp_path))
    data = tmp_path / "data" / "toy_archive"
    data.mkdir(parents=True)
    (data / "a.off").write_bytes(b"x" * 50_000)
    os.utime(data, (1, 1))  # the oldest entry: the first to go by age or size
    os.utime(data / "a.off", (1, 1))
    # another process holds the unpacked archive, as a dataset run reading it does
    monkeypatch.setenv("SPECDESC_CACHE", str(tmp_path))
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys; from specdesc.caches import hold; hold(sys.argv[1]); print('held', flush=True);"
         " sys.stdin.read()", str(data)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"  # a sign, not a sleep
        assert main(["cache", "prune", "--root", str(tmp_path), "--max-size", "1K", "--dry-run"]) == 0
        out = capsys.readouterr().out
        assert "would remove 4 entries" in out and "in use" in out and "toy_archive" in out
        listed = [line for line in out.splitlines() if line.strip().startswith(("spectra", "features"))]
        assert len(listed) == 4 and all(".npz" in line for line in listed), out  # each entry, not a summary
        held = prune(tmp_path, max_size=1024, in_use=(kept := []))
        assert data.is_dir() and [e.path for e in kept] == [data] and len(held) == 4
    finally:
        holder.communicate("")
    assert [e.path for e in prune(tmp_path, kinds=("data",))] == [data] and not data.exists()  # released
