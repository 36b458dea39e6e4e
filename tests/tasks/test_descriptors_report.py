"""The descriptor report end to end on a small synthetic set: every registered descriptor in its tables."""

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from experiments.runner import run
from specdesc import DESCRIPTORS, SpecdescError

CONF = Path(__file__).resolve().parents[2] / "conf"


def cfg_with(overrides):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose(config_name="config", overrides=overrides)


def test_the_quick_descriptor_report(tmp_path):
    cfg = cfg_with(["experiment=descriptors_quick", f"paths.cache={tmp_path / 'c'}", "compute.n_jobs=1",
                    "task.datasets.synthetic.params.n_classes=3", "task.datasets.synthetic.params.per_class=4",
                    "task.n_splits=2", "task.n_repeats=1", "task.timing_shapes_per_class=1"])
    res = run(cfg, tmp_path / "out")
    names = DESCRIPTORS.names() + ["bof_wks", "ssbof_wks"]  # and the task's variants: the bags of WKS
    r = res["datasets"]["synthetic"]
    assert set(r["retrieval"]) == set(names) == set(r["svm"]) == set(r["seconds_per_shape"])
    # the bags learnt from a held-out half and were scored on the other half only; the SVM fitted them per fold
    assert "held-out 6 of 12" in r["vocabulary"]
    for n in ("bof", "ssbof", "bof_wks", "ssbof_wks"):
        assert r["retrieval"][n]["euclidean"]["n_shapes"] == 6 and r["svm"][n]["ttest_vs_lesi"]["n_splits"] == 2
    assert set(r["retrieval"]["shapedna"]) == {"euclidean", "wesd"} and set(r["retrieval"]["gps"]) == {"euclidean", "chi2"}
    for n in names:
        e = r["retrieval"][n]["euclidean"]
        assert 0 <= e["mAP"] <= 1 and len(e["pr"]) == 10 and e["n_failed"] == 0, n
    assert r["svm"]["gps"]["ttest_vs_lesi"]["n_splits"] == 2 and r["svm"]["lesi"]["ttest_vs_lesi"] is None
    text = (tmp_path / "out" / "report.md").read_text()
    assert "Which descriptor wins where" in text and "Isomap" in text and "wesd" in text
    assert "BoF (WKS)" in text and "fitted anew on each training fold" in text and "never from these" in text
    from specdesc.descriptors import build_descriptor

    saved = build_descriptor("bof").load_state(tmp_path / "out" / "vocabularies" / "synthetic_bof.npz")
    assert saved.is_fitted and len(saved.fitted_on_) == 6  # the held-out half it learnt from
    assert (tmp_path / "out" / "figures" / "precision_recall.png").is_file()


def test_the_descriptor_report_refuses_the_single_groups(tmp_path):
    for extra in (["descriptor=gps"], ["dataset=tosca"]):
        with pytest.raises(SpecdescError, match="does not use the .* group: choose with task.descriptors"):
            run(cfg_with(["experiment=descriptors_quick"] + extra), tmp_path)
    with pytest.raises(SpecdescError, match="runs on meshes .*: leave representation=mesh"):
        run(cfg_with(["experiment=descriptors_quick", "representation=pointcloud"]), tmp_path)
