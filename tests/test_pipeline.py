import numpy as np
import pytest

import specdesc
from specdesc.features import FeatureSet
from specdesc.pipeline import compute_features
from specdesc.datasets import FolderDataset, Synthetic
from specdesc.mesh.shapes import blob, icosphere


@pytest.fixture
def folder_with_bad_shapes(tmp_path):
    rows = []
    for i in range(4):
        specdesc.write_mesh(blob(2, seed=i), tmp_path / f"good{i}.off")
        rows.append((f"good{i}.off", "a" if i < 2 else "b"))
    (tmp_path / "broken.off").write_text("OFF\n10 4 0\n0 0 0\n")  # truncated
    specdesc.write_mesh(icosphere(0), tmp_path / "tiny.off")  # 12 vertices: too few for 33 eigenvalues
    rows += [("broken.off", "a"), ("tiny.off", "b")]
    (tmp_path / "labels.csv").write_text("file,class\n" + "".join(f"{f},{c}\n" for f, c in rows))
    return FolderDataset(tmp_path)


def test_failures_are_isolated_and_reported(folder_with_bad_shapes):
    out = compute_features(folder_with_bad_shapes, ["lesi", "shapedna"], cache=False)
    for label, fs in out.items():
        assert fs.n_shapes == 4 and list(fs.names) == ["good0.off", "good1.off", "good2.off", "good3.off"]
        assert fs.X.shape == (4, 33)
        stages = {f.name: f.stage for f in fs.failures}
        assert stages == {"broken.off": "load", "tiny.off": "spectrum"}
        broken = next(f for f in fs.failures if f.name == "broken.off")
        assert "truncated" in broken.error and "broken.off" in broken.error and broken.descriptor == label
        tiny = next(f for f in fs.failures if f.name == "tiny.off")
        assert "12 vertices" in tiny.error


def test_parallel_equals_serial_and_matches_describe():
    ds = Synthetic(n_classes=2, per_class=3)
    a = compute_features(ds, ["lesi", "gps"], n_jobs=1, cache=False)
    b = compute_features(ds, ["lesi", "gps"], n_jobs=2, cache=False)
    for k in a:
        np.testing.assert_array_equal(a[k].X, b[k].X)
        assert list(a[k].names) == list(b[k].names)
    r = ds.records()[4]
    np.testing.assert_allclose(a["lesi"].X[4], specdesc.describe(ds.load(r), "lesi", cache=False), rtol=1e-9)


def test_featureset_roundtrip(tmp_path):
    ds = Synthetic(n_classes=2, per_class=2)
    fs = compute_features(ds, ["shapedna"], cache=False)["shapedna"]
    back = FeatureSet.load(fs.save(tmp_path / "f.npz"))
    np.testing.assert_array_equal(back.X, fs.X)
    assert list(back.labels) == list(fs.labels) and back.params == fs.params and back.descriptor == "shapedna"


def test_prefetch_fills_the_cache_for_later_descriptors(tmp_path, monkeypatch):
    from specdesc.spectrum import compute as cm

    calls = []
    real = cm.eigensolve
    monkeypatch.setattr(cm, "eigensolve", lambda A, B, k, **kw: calls.append(k) or real(A, B, k, **kw))
    ds = Synthetic(n_classes=1, per_class=2)
    cache = specdesc.SpectrumCache(tmp_path)
    compute_features(ds, ["shapedna"], cache=cache, prefetch=["cshapedna", "gps"])
    assert calls == [67, 67]
    compute_features(ds, ["cshapedna", "gps", "shapedna_normalized"], cache=cache)
    assert calls == [67, 67]  # all served from the cache


def test_dask_local_cluster_equals_joblib():
    pytest.importorskip("distributed")
    ds = Synthetic(n_classes=2, per_class=3)
    a = compute_features(ds, ["lesi", "shapedna"], n_jobs=2, cache=False)
    b = compute_features(ds, ["lesi", "shapedna"], n_jobs=2, cache=False, backend="dask")
    for k in a:
        np.testing.assert_array_equal(a[k].X, b[k].X)
        assert list(a[k].names) == list(b[k].names) and b[k].n_failed == 0


def test_dask_isolates_failures(folder_with_bad_shapes):
    pytest.importorskip("distributed")
    out = compute_features(folder_with_bad_shapes, ["lesi"], n_jobs=2, cache=False, backend="dask")["lesi"]
    assert out.n_shapes == 4 and {f.name: f.stage for f in out.failures} == {"broken.off": "load", "tiny.off": "spectrum"}


def test_cleaning_reports_from_worker_processes_reach_the_log(tmp_path, caplog):
    """The trial's finding: cleaning reports never reached run.log under joblib or Dask."""
    rows = []
    for i in range(3):
        m = blob(2, seed=i)
        if i == 1:  # an isolated vertex to be cleaned away
            m = specdesc.Mesh(np.vstack([m.verts, [[9.0, 9.0, 9.0]]]), m.faces)
        specdesc.write_mesh(m, tmp_path / f"m{i}.off")
        rows.append(f"m{i}.off,a")
    (tmp_path / "labels.csv").write_text("file,class\n" + "\n".join(rows) + "\n")
    with caplog.at_level("INFO"):
        compute_features(FolderDataset(tmp_path), ["lesi"], n_jobs=2, cache=False)
    assert f"{tmp_path / 'm1.off'}: removed 1 unreferenced (isolated) vertices" in caplog.text


def test_a_small_mesh_failure_quotes_its_own_need_not_the_prefetch(tmp_path):
    """The trial's finding: a small mesh's shapedna failure quoted cShape-DNA's 66 prefetched
    eigenvalues."""
    ds = FolderDataset(_folder(tmp_path, icosphere(1)))  # 42 vertices: fine for 33, not for 66
    fs = compute_features(ds, ["shapedna"], cache=False, prefetch=["cshapedna", "gps"])["shapedna"]
    assert fs.n_shapes == 1 and fs.n_failed == 0
    tiny = FolderDataset(_folder(tmp_path / "t", icosphere(0)))  # 12 vertices
    (f,) = compute_features(tiny, ["shapedna"], cache=False, prefetch=["cshapedna"])["shapedna"].failures
    assert "asked for 33 nonzero eigenvalues" in f.error and "66" not in f.error


def _folder(root, mesh):
    root.mkdir(parents=True, exist_ok=True)
    specdesc.write_mesh(mesh, root / "m.off")
    (root / "labels.csv").write_text("file,class\nm.off,a\n")
    return root


def test_failure_lines_are_not_written_onto_the_progress_bar(folder_with_bad_shapes, capfd):
    import logging
    import sys

    handler = logging.StreamHandler(sys.stderr)
    logging.getLogger().addHandler(handler)
    try:
        compute_features(folder_with_bad_shapes, ["lesi"], cache=False, progress=True)
    finally:
        logging.getLogger().removeHandler(handler)
    err = capfd.readouterr().err
    assert "shape/s" in err  # the bar was drawn
    for line in ("broken.off failed (*, load)", "tiny.off failed (lesi, spectrum)"):
        at = err.index(line)
        assert err[at - 1] in "\r\n", repr(err[max(0, at - 40) : at + 10])


def test_bad_n_jobs_is_refused_in_one_line():
    """Issue 22, finding 7: compute.n_jobs=0 gave a joblib traceback."""
    ds = Synthetic(n_classes=1, per_class=2)
    for bad in (0, 1.5, True, "2"):
        with pytest.raises(specdesc.SpecdescError, match="n_jobs must be a number of worker processes"):
            compute_features(ds, ["lesi"], n_jobs=bad, cache=False)


def test_two_records_of_one_name_are_refused():
    """Rows, failures and results are matched by name: a dataset naming two shapes alike is an error."""
    from specdesc.datasets.base import ShapeRecord

    ds = Synthetic(n_classes=1, per_class=2)
    ds._records = [ShapeRecord("same", "a", "x.off"), ShapeRecord("same", "b", "x.ply")]
    with pytest.raises(specdesc.SpecdescError, match="both named 'same' \\(x.off and x.ply\\)"):
        compute_features(ds, ["lesi"], cache=False)


def test_dask_leaves_no_scratch_folder(tmp_path, monkeypatch):
    """Issue 22: compute=dask left a dask-scratch-space folder in the system temp directory."""
    pytest.importorskip("distributed")
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    compute_features(Synthetic(n_classes=1, per_class=2), ["lesi"], n_jobs=1 + 1, cache=False, backend="dask")
    assert not list(tmp_path.iterdir()), list(tmp_path.iterdir())
