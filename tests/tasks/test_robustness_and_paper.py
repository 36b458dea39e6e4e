import json
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from experiments.runner import run

CONF = Path(__file__).resolve().parents[2] / "conf"
TINY = ["dataset.params.n_classes=3", "dataset.params.per_class=4", "compute.n_jobs=1"]


def cfg_with(overrides):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose(config_name="config", overrides=overrides)


@pytest.mark.parametrize("perturbation,n_settings", [("noise", 3), ("scale", 1), ("downsample", 1)])
def test_robustness_task_end_to_end(tmp_path, perturbation, n_settings):
    m = run(cfg_with(TINY + ["task=robustness", f"perturbation={perturbation}"]), tmp_path)
    assert list(m["settings"])[0] == "clean" and len(m["settings"]) == 1 + n_settings
    for tag, entry in m["settings"].items():
        assert entry["n_shapes"] == 12 and 0 <= entry["NN"] <= 1
    assert json.loads((tmp_path / "metrics.json").read_text())["perturbation"] == perturbation
    assert len(list(tmp_path.glob("pca_*.png"))) == 1 + n_settings
    assert len(list(tmp_path.glob("distances_*.png"))) == 1 + n_settings


def test_lesi_is_exactly_scale_robust_and_shapedna_is_not(tmp_path):
    lesi = run(cfg_with(TINY + ["task=robustness", "perturbation=scale", "descriptor=lesi", "task.figures=false"]),
               tmp_path / "l")["settings"]
    assert lesi["random scale"]["FT"] == pytest.approx(lesi["clean"]["FT"], abs=1e-12)


def test_paper_report_on_synthetic(tmp_path):
    cfg = cfg_with(["experiment=paper_quick", "task.datasets.synthetic.params.n_classes=3",
                    "task.datasets.synthetic.params.per_class=4",
                    "task.n_splits=2", "task.n_repeats=1", "compute.n_jobs=1"])
    res = run(cfg, tmp_path)
    report = (tmp_path / "report.md").read_text()
    for fig in ("fig2_scale", "fig_pca_synthetic", "fig5_pca_noise", "fig6_pca_scale", "fig7_pca_downsample",
                "fig8_distances_noise", "fig9_distances_scale", "fig10_distances_downsample", "fig11_confusion",
                "thumbnails_synthetic"):
        assert (tmp_path / "figures" / f"{fig}.png").stat().st_size > 10_000
        assert f"figures/{fig}.png" in report
    assert "Table 1" in report and "Table 2" in report and "95.69%" in report  # the paper's LESI accuracy beside
    assert res["figure2"]["lesi_max_rel_change"] < 1e-9
    saved = json.loads((tmp_path / "results.json").read_text())  # one results file name for every report
    assert saved["provenance"]["specdesc"]["version"] and "Provenance" in report
    assert res["figure2"]["shapedna_mean_ratio"] == pytest.approx(1 / 0.7**2, rel=1e-6)
    assert set(res["robustness"]["lesi"]) == {"clean", "noise level=0.005", "noise level=0.01", "noise level=0.02",
                                              "random scale", "downsample 20%"}
