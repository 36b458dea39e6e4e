import io
import tarfile

import numpy as np
import pytest

import specdesc
from specdesc import SpecdescError
from specdesc.datasets import DATASETS, FolderDataset, McGill, Synthetic, benchmark_dir, build_dataset
from specdesc.mesh.shapes import blob


def make_folder(tmp_path, layout="csv"):
    root = tmp_path / "meshes"
    root.mkdir()
    rows = []
    for c in ("a", "b"):
        for i in range(3):
            m = blob(1, seed=hash((c, i)) % 1000)
            if layout == "csv":
                specdesc.write_mesh(m, root / f"{c}{i}.off")
                rows.append(f"{c}{i}.off,{c}")
            else:
                (root / c).mkdir(exist_ok=True)
                specdesc.write_mesh(m, root / c / f"{c}{i}.obj")
    if layout == "csv":
        (root / "labels.csv").write_text("file,class\n" + "\n".join(rows) + "\n")
    return root


@pytest.mark.parametrize("layout", ["csv", "subfolders"])
def test_folder_dataset_layouts(tmp_path, layout):
    ds = FolderDataset(make_folder(tmp_path, layout))
    assert len(ds) == 6 and ds.classes == ["a", "b"] and list(ds.labels).count("a") == 3
    m = ds.load(ds.records()[0])
    assert isinstance(m, specdesc.Mesh) and m.n_verts == 42


def test_folder_errors(tmp_path):
    with pytest.raises(SpecdescError, match="not found"):
        FolderDataset(tmp_path / "none")
    with pytest.raises(SpecdescError, match="no shapes"):
        FolderDataset(tmp_path)
    (tmp_path / "labels.csv").write_text("name,label\nx.off,a\n")
    with pytest.raises(SpecdescError, match="header 'file,class'"):
        FolderDataset(tmp_path)
    with pytest.raises(SpecdescError, match=r"needs a root.*dataset\.params\.root="):
        build_dataset("folder")


def test_mcgill_published_layout(tmp_path):
    for c in ("ants", "crabs"):
        d = tmp_path / c / f"{c}Ply"
        d.mkdir(parents=True)
        for i in range(2):
            specdesc.write_mesh(blob(1, seed=i), d / f"{c[0]}{i}.ply")
        (tmp_path / c / f"{c}Im").mkdir()
        (tmp_path / c / f"{c}Im" / "x.ply").write_text("not a mesh")  # image folders are ignored
    ds = McGill(tmp_path)
    assert len(ds) == 4 and ds.classes == ["ants", "crabs"]
    assert ds.load(ds.records()[0]).n_verts == 42


def test_mcgill_without_root_says_where_to_get_it(tmp_path):
    with pytest.raises(SpecdescError) as ei:
        build_dataset("mcgill")
    assert "dataset.params.root=" in str(ei.value) and "McGill" in str(ei.value)
    with pytest.raises(SpecdescError, match="Ply"):
        McGill(tmp_path)


def test_synthetic_is_deterministic_varied_and_quick():
    import time

    t = time.perf_counter()
    ds = Synthetic()
    meshes = [ds.load(r) for r in ds]
    assert time.perf_counter() - t < 10
    assert len(ds.classes) >= 6 and all(np.sum(ds.labels == c) >= 8 for c in ds.classes)
    again = [Synthetic().load(r) for r in Synthetic()]
    assert [m.fingerprint() for m in meshes] == [m.fingerprint() for m in again]
    assert Synthetic(seed=1).load(Synthetic(seed=1).records()[0]).fingerprint() != meshes[0].fingerprint()
    n = np.array([m.n_verts for m in meshes])
    areas = np.array([m.area for m in meshes[:8]])  # one class: scale varies
    assert n.max() > 2 * n.min() and areas.max() > 2 * areas.min()
    for c in ds.classes:
        scales = [dict(r.spec)["scale"] for r in ds if r.label == c]
        assert max(scales) > 1.5 * min(scales)
    assert all(m.is_closed() and m.components()[0] == 1 for m in meshes)


def test_registry_lists_datasets():
    assert {"folder", "tosca", "shrec07", "mcgill", "synthetic"} <= set(DATASETS.names())
    with pytest.raises(SpecdescError, match="no parameter"):
        build_dataset("synthetic", n_clases=3)


def test_archives_unpack_once_into_the_cache(tmp_path, monkeypatch):
    data = tmp_path / "data"
    data.mkdir()
    with tarfile.open(data / "toy.tar.xz", "w:xz") as tf:
        for name, text in [("toy/labels.csv", "file,class\n"), ("toy/LICENSE.txt", "x")]:
            b = text.encode()
            info = tarfile.TarInfo(name)
            info.size = len(b)
            tf.addfile(info, io.BytesIO(b))
    monkeypatch.setenv("SPECDESC_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("SPECDESC_DATA", str(data))
    d = benchmark_dir("toy")
    assert d == tmp_path / "cache" / "data" / "toy" and (d / "labels.csv").is_file()
    (d / "marker").write_text("still here")
    assert benchmark_dir("toy") == d and (d / "marker").exists()  # not unpacked again
    # no temporary folder left behind; the lock file that marks the archive in use stays beside it
    assert [p.name for p in (tmp_path / "cache" / "data").iterdir() if p.name.startswith(".")] == [".toy.lock"]
    with pytest.raises(SpecdescError, match="neither"):
        benchmark_dir("other")


@pytest.mark.data
def test_tosca_and_shrec07_records(tosca_dir, shrec_dir):
    t = build_dataset("tosca", root=str(tosca_dir))
    assert len(t) == 76 and t.summary()["classes"] == {"cat": 11, "centaur": 6, "david": 7, "dog": 9, "horse": 8,
                                                       "michael": 20, "victoria": 12, "wolf": 3}
    s = build_dataset("shrec07", root=str(shrec_dir))
    assert len(s) == 400 and len(s.classes) == 20 and set(s.summary()["classes"].values()) == {20}


def test_every_dataset_takes_classes():
    for name in DATASETS.names():
        assert "classes" in DATASETS.parameters(name), name
    ds = Synthetic(classes=["cone", "capsule"])
    assert ds.classes == ["capsule", "cone"] and len(ds) == 20  # dataset order kept
    full = Synthetic()
    kept = [r for r in full if r.label in ("capsule", "cone")]
    assert [r.name for r in ds] == [r.name for r in kept]
    assert ds.load(ds.records()[0]).fingerprint() == full.load(kept[0]).fingerprint()
    with pytest.raises(SpecdescError) as ei:
        Synthetic(classes=["capsule", "pyramid"])
    msg = str(ei.value)
    assert "no class 'pyramid'" in msg and "its classes: capsule, spindle, dumbbell, beads, cone, ripples" in msg
    with pytest.raises(SpecdescError, match="no class 'z'"):
        full.subset(classes=["z"])


def test_classes_from_a_folder_and_from_hydra(tmp_path):
    root = make_folder(tmp_path)
    assert FolderDataset(root, classes=["b"]).classes == ["b"] and len(FolderDataset(root, classes=["b"])) == 3
    from hydra import compose, initialize_config_dir
    from pathlib import Path

    from experiments.config import dataset_from_cfg

    conf = Path(__file__).resolve().parents[2] / "conf"
    with initialize_config_dir(config_dir=str(conf), version_base="1.3"):
        cfg = compose(config_name="config", overrides=["dataset.params.classes=[bulb,cone]",
                                                       "dataset.params.n_classes=8"])
    assert dataset_from_cfg(cfg).classes == ["cone", "bulb"]


@pytest.mark.data
def test_shrec07_mcgill_stand_in(shrec_dir):
    from specdesc.datasets import MCGILL_CLASSES

    ds = build_dataset("shrec07_mcgill", root=str(shrec_dir))
    assert len(ds) == 140 and set(ds.summary()["classes"].values()) == {20}
    assert set(ds.classes) == set(MCGILL_CLASSES) == {"ant", "glasses", "hand", "human", "octopus", "plier", "teddy"}
    assert MCGILL_CLASSES["glasses"] == "spectacles"
    assert all(m in ds.description for m in ("crabs", "snakes", "spiders", "spectacles"))
    full = build_dataset("shrec07", root=str(shrec_dir))
    assert [r.name for r in ds] == [r.name for r in full if r.label in MCGILL_CLASSES]
    assert build_dataset("shrec07_mcgill", root=str(shrec_dir), classes=["hand"]).classes == ["hand"]
    with pytest.raises(SpecdescError, match="no class 'cup'"):  # a SHREC'07 class McGill lacks
        build_dataset("shrec07_mcgill", root=str(shrec_dir), classes=["cup"])


def test_a_shape_file_labels_csv_does_not_list_is_named(tmp_path, caplog):
    """Issue 33, finding 11: a mesh in a labels.csv folder that labels.csv does not list was skipped
    without a word."""
    from specdesc import write_mesh
    from specdesc.datasets import build_dataset
    from specdesc.mesh.shapes import icosphere

    for name in ("a.off", "b.off", "forgotten.off"):
        write_mesh(icosphere(1), tmp_path / name)
    (tmp_path / "labels.csv").write_text("file,class\na.off,x\nb.off,y\n")
    with caplog.at_level("WARNING"):
        ds = build_dataset("folder", root=str(tmp_path))
    assert len(ds) == 2
    assert "1 shape files are not in labels.csv and are not read: forgotten.off" in caplog.text
