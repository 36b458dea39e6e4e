"""Point clouds through the tasks: the representation group, a folder of point-cloud files,
cross-representation retrieval and the quick point-cloud report, end to end on synthetic data."""

import json
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

import specdesc
from experiments.config import descriptor_from_cfg
from experiments.runner import run
from specdesc import PointCloud, SpecdescError, sample_points
from specdesc.datasets import build_dataset
from specdesc.mesh.shapes import blob
from specdesc.datasets import PerturbedDataset

CONF = Path(__file__).resolve().parents[2] / "conf"
TINY = ["dataset.params.n_classes=3", "dataset.params.per_class=4", "compute.n_jobs=1", "compute.prefetch=[]"]


def cfg_with(overrides):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose(config_name="config", overrides=overrides)


def test_the_descriptor_picks_its_operator_for_the_kind_of_shape_unless_one_is_set():
    """One rule, on the descriptor (Descriptor.for_kind): cotangent on meshes, robust on point clouds."""
    assert descriptor_from_cfg(cfg_with(["descriptor=shapedna"]).descriptor, kind="mesh").operator == "cotangent"
    cloud = cfg_with(["descriptor=shapedna", "representation=pointcloud"])
    assert descriptor_from_cfg(cloud.descriptor, kind="pointcloud").operator == "robust"
    lesi = cfg_with(["descriptor=lesi", "representation=pointcloud"]).descriptor
    assert descriptor_from_cfg(lesi, kind="pointcloud").operator == "graph"
    mine = cfg_with(["descriptor=gps", "representation=pointcloud", "descriptor.operator=graph"])
    assert descriptor_from_cfg(mine.descriptor, kind="pointcloud").operator == "graph"
    from specdesc import build_descriptor

    assert build_descriptor("hks").for_kind("pointcloud").operator == "robust"
    assert build_descriptor("hks").for_kind("mesh") == build_descriptor("hks")


def test_a_run_on_point_clouds_and_its_cache(tmp_path):
    over = TINY + ["representation=pointcloud", "representation.n_points=600", f"paths.cache={tmp_path / 'c'}",
                   "task.figures=false"]
    for d in ("lesi", "shapedna"):
        m = run(cfg_with(over + [f"descriptor={d}"]), tmp_path / d)
        assert m["n_shapes"] == 12 and m["n_failed"] == 0 and m["representation"] == "pointcloud"
        assert m["n_points"] == 600 and m["operator"] == ("graph" if d == "lesi" else "robust")
    clouds = list((tmp_path / "c" / "meshes").rglob("*.npz"))
    assert len(clouds) == 12  # sampled once, shared by both descriptors


def test_an_explicit_cotangent_on_point_clouds_fails_saying_what_to_use(tmp_path):
    """Before any shape is sampled or solved (the trial's finding: it failed shape by shape)."""
    over = TINY + ["representation=pointcloud", "representation.n_points=300", "descriptor=shapedna",
                   "descriptor.operator=cotangent", f"paths.cache={tmp_path / 'c'}", "task.figures=false"]
    with pytest.raises(SpecdescError, match="shapedna on .*: the cotangent operator needs a mesh, not a point cloud: "
                                            "use operator 'robust'"):
        run(cfg_with(over), tmp_path)
    assert not list((tmp_path / "c").rglob("*.npz"))
    with pytest.raises(SpecdescError, match="unknown representation.method 'poison'"):
        run(cfg_with(TINY + ["representation=pointcloud", "representation.method=poison"]), tmp_path)


def test_distances_are_checked_before_any_work(tmp_path):
    over = TINY + [f"paths.cache={tmp_path / 'c'}", "task.figures=false"]
    with pytest.raises(SpecdescError, match="unknown distance 'wsed'.*Did you mean 'wesd'"):
        run(cfg_with(over + ["task.distance=wsed"]), tmp_path)
    assert not list((tmp_path / "c").rglob("*.npz"))
    with pytest.raises(SpecdescError, match="lesi's values are not eigenvalues .*normalize=false"):
        run(cfg_with(over + ["task.distance=wesd"]), tmp_path)  # LESI's log-normalized values start at 0
    assert not list((tmp_path / "c").rglob("*.npz"))  # refused before any spectrum was computed
    m = run(cfg_with(over + ["task.distance=wesd", "descriptor.params.normalize=false"]), tmp_path / "raw")
    assert m["distance"] == "wesd" and 0 <= m["mAP"] <= 1


def test_sampled_dataset_is_seeded_per_shape_and_cached(tmp_path):
    ds = build_dataset("synthetic", n_classes=2, per_class=2)
    a = PerturbedDataset(ds, "sample_points", {"n_points": 400}, seed=0, cache=tmp_path)
    r0, r1 = ds.records()[:2]
    x = a.load(r0)
    assert isinstance(x, PointCloud) and x.n_points == 400 and a.load(r0) == x
    assert PerturbedDataset(ds, "sample_points", {"n_points": 400}, seed=0, cache=False).load(r0) == x
    assert not np.array_equal(a.load(r1).points[:10], x.points[:10])
    # a cloud given to the transformation keeps a seeded subset of its points
    sub = specdesc.perturbations.perturb(x, "sample_points", seed=1, n_points=100)
    assert sub.n_points == 100 and set(map(tuple, sub.points)) <= set(map(tuple, x.points))


def test_a_folder_of_point_cloud_files(tmp_path):
    root = tmp_path / "clouds"
    for c, shape_seed in (("round", 1), ("lumpy", 7)):
        (root / c).mkdir(parents=True)
        for i in range(3):
            pc = sample_points(blob(3, seed=shape_seed, amplitude=0.05 + 0.25 * (c == "lumpy")), 800, seed=i)
            specdesc.write_shape(pc, root / c / f"{c}{i}.{'xyz' if i % 2 else 'ply'}")
    (root / "notes.txt").write_text("not a point cloud\n")  # .txt is not read in the subfolder layout
    ds = build_dataset("folder", root=root)
    assert len(ds) == 6 and all(isinstance(ds.load(r), PointCloud) for r in ds)
    m = run(cfg_with(["dataset=folder", f"dataset.params.root={root}", "compute.n_jobs=1", "compute.cache=false",
                      "task.figures=false", "descriptor=shapedna", "representation=pointcloud",
                      "representation.n_points=null"]), tmp_path / "out")
    assert m["n_shapes"] == 6 and m["operator"] == "robust" and m["NN"] == 1.0


def test_cross_representation_retrieval(tmp_path):
    over = TINY + ["descriptor=shapedna_normalized", "task.query_representation=pointcloud",
                   "task.query.n_points=800", f"paths.cache={tmp_path / 'c'}", "task.figures=false"]
    m = run(cfg_with(over), tmp_path / "x")
    assert m["operator"] == "cotangent" and m["query"]["operator"] == "robust" and m["query"]["n_points"] == 800
    assert m["n_queries"] == m["n_database"] == 12 and 0 <= m["self_match"] <= 1
    assert m["NN"] == 1.0  # measured on 60 synthetic shapes: NN 1.0, FT 0.99 at 1,000 points
    assert (tmp_path / "x" / "features_query.npz").is_file()
    saved = json.loads((tmp_path / "x" / "metrics.json").read_text())
    assert saved["self_match"] == m["self_match"]


def test_the_quick_point_cloud_report_end_to_end(tmp_path):
    cfg = cfg_with(["experiment=pointclouds_quick", f"paths.cache={tmp_path / 'c'}", "task.n_points=[300,600]",
                    "task.knn_sweep.n_points=300", "task.knn_sweep.n_neighbors=[6]", "compute.n_jobs=1",
                    "task.datasets.synthetic.params.n_classes=3", "task.datasets.synthetic.params.per_class=4"])
    res = run(cfg, tmp_path / "out")
    text = (tmp_path / "out" / "report.md").read_text()
    for needle in ("retrieval on meshes and on point clouds", "point-cloud queries against the mesh database",
                   "LESI's kNN graph", "The paper's claim"):
        assert needle in text
    assert (tmp_path / "out" / "figures" / "ft_points_synthetic.png").is_file()
    assert (tmp_path / "out" / "figures" / "clouds.png").stat().st_size > 10_000 and "figures/clouds.png" in text
    r = res["datasets"]["synthetic"]["retrieval"]
    assert set(r["lesi"]) == {"mesh", "300 points", "600 points"} and r["gps"]["300 points"]["operator"] == "robust"
    assert set(res["knn_sweep"]) == {"n_neighbors=6, t_rule=dmax", "n_neighbors=6, t_rule=median"}
    assert "synthetic" in res["claim"]


def test_the_point_cloud_report_refuses_the_single_groups(tmp_path):
    with pytest.raises(SpecdescError, match="does not use the descriptor group"):
        run(cfg_with(["experiment=pointclouds_quick", "descriptor=gps"]), tmp_path)
    with pytest.raises(SpecdescError, match="makes its own point clouds .*: leave representation=mesh"):
        run(cfg_with(["experiment=pointclouds_quick", "representation=pointcloud"]), tmp_path)
    with pytest.raises(SpecdescError, match="experiment=pointclouds is the point-cloud report"):
        run(cfg_with(["experiment=paper_quick", "representation=pointcloud"]), tmp_path)
