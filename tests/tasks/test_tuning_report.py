"""The tuning report end to end on two small synthetic sets: choices made on one, scored on the other."""

from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from experiments.runner import run
from specdesc import SpecdescError
from specdesc.evaluation.tuning import grid

CONF = Path(__file__).resolve().parents[2] / "conf"
NAMES = ["lesi", "hks", "shapedna", "gps"]


def cfg_with(overrides):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose(config_name="config", overrides=overrides)


def small(tmp_path, *extra):
    return cfg_with(["experiment=tuning_quick", f"paths.cache={tmp_path / 'c'}", "compute.n_jobs=1",
                     f"task.descriptors=[{','.join(NAMES)}]",
                     "task.datasets.synthetic.params.n_classes=3", "task.datasets.synthetic.params.per_class=4",
                     "task.datasets.synthetic_b.params.n_classes=3", "task.datasets.synthetic_b.params.per_class=4",
                     "+task.space.gps.n_eigs=[10,15]", "+task.space.gps.n_bins=null", *extra])


def test_the_quick_tuning_report(tmp_path):
    res = run(small(tmp_path), tmp_path / "out")
    a, b = "synthetic", "synthetic_b"
    for n in NAMES:
        settings, _ = grid(n, override={"n_eigs": [10, 15], "n_bins": None} if n == "gps" else None)
        assert res["grids"][n] == [s.label for s in settings]
        for src, dst in ((a, b), (b, a)):
            scores = res["datasets"][src]["scores"][n]
            best = int(np.argmax([s["mAP"] for s in scores]))  # the first of the highest
            assert res["chosen"][n][src] == settings[best].label
            moved = res["datasets"][dst]["retrieval"][n][f"from_{src}"]
            assert moved["setting"] == settings[best].label
            assert moved["mAP"] == res["datasets"][dst]["scores"][n][best]["mAP"]  # scored where it was not chosen
            entry = res["datasets"][dst]["retrieval"][n]
            assert entry["oracle"]["mAP"] >= max(moved["mAP"], entry["default"]["mAP"])
        cv = res["datasets"][a]["nested_cv"][n]
        assert len(cv["fold_accuracies"]) == 3 and 0 <= cv["accuracy_mean"] <= 1
        assert (tmp_path / "out" / "figures" / f"sensitivity_{n}.png").is_file()
    assert set(res["defaults"]) == set(NAMES)
    text = (tmp_path / "out" / "report.md").read_text()
    for part in ("default, transferred and oracle retrieval", "nested cross-validation", "Defaults on the evidence",
                 "Which descriptor wins where, on transferred settings", "upper bound, not a result"):
        assert part in text


def test_the_tuning_report_refuses_a_space_for_a_descriptor_it_does_not_tune(tmp_path):
    with pytest.raises(SpecdescError, match="task.space names wks"):
        run(small(tmp_path, "+task.space.wks.sigma=[0.1]"), tmp_path / "out")
    with pytest.raises(SpecdescError, match="task.metric must be one of"):
        run(small(tmp_path, "task.metric=AUC"), tmp_path / "out")


def test_a_fitted_descriptor_is_tuned_on_another_vocabulary_and_fitted_per_outer_fold(tmp_path):
    cfg = cfg_with(["experiment=tuning_quick", f"paths.cache={tmp_path / 'c'}", "compute.n_jobs=1",
                    "task.descriptors=[hks,bof]", "task.datasets.synthetic.params.n_classes=3",
                    "task.datasets.synthetic.params.per_class=4", "task.datasets.synthetic_b.params.n_classes=3",
                    "task.datasets.synthetic_b.params.per_class=4", "+task.space.bof.n_words=[4,6]",
                    "+task.space.bof.width=null", "+task.space.bof.n_samples=[40]", "task.figures=false"])
    res = run(cfg, tmp_path / "out")
    assert res["vocabulary"] == {"synthetic": "all 12 synthetic_b shapes", "synthetic_b": "all 12 synthetic shapes"}
    assert res["grids"]["bof"] == [s.label for s in grid("bof", override={"n_words": [4, 6], "width": None,
                                                                         "n_samples": [40]})[0]]
    for d in ("synthetic", "synthetic_b"):
        cv = res["datasets"][d]["nested_cv"]["bof"]
        assert len(cv["fold_accuracies"]) == 3 and len(cv["settings"]) == 3  # the defaults and the two
        assert all(s["n_shapes"] == 12 for s in res["datasets"][d]["scores"]["bof"])  # the whole database scored
    assert "fitted anew on each outer training fold" in (tmp_path / "out" / "report.md").read_text()
