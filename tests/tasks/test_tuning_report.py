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


def test_defaults_change_where_both_directions_agree_on_a_setting_or_on_axes_that_beat_the_default(tmp_path):
    from experiments.report import Report
    from experiments.reports.tuning import _defaults

    settings, _ = grid("hks")
    labels = [s.label for s in settings]

    def at(**moved):  # the index of the default with these axes moved
        want = {a: moved.get(a.replace("+", "_"), v) for a, v in settings[0].values}
        return next(i for i, s in enumerate(settings) if all(str(v) == str(want[a]) for a, v in s.values))

    fifty, tosca_pick = at(n_eigs=50), at(n_eigs=50, t_min_t_max=(0.003, 0.3), log=True)
    shrec_pick = at(n_eigs=50, log=False, t_min_t_max=(0.01, 1.0))
    assert shrec_pick == fifty and tosca_pick != fifty and fifty != 0

    def scores(high: dict):
        return [{"mAP": high.get(i, 0.5), "FT": 0.4, "n_failed": 0} for i in range(len(settings))]

    def verdict(chosen, sc_a, sc_b):
        res = {}
        _defaults(Report(tmp_path), ["hks"], {"hks": settings}, {"A": {"hks": sc_a}, "B": {"hks": sc_b}},
                  {"hks": chosen}, ["A", "B"], res)
        return res["defaults"]["hks"]

    # the same setting chosen both ways: it becomes the default
    v = verdict({"A": tosca_pick, "B": tosca_pick}, scores({tosca_pick: 0.9}), scores({tosca_pick: 0.8}))
    assert v["setting"] == labels[tosca_pick] and v["verdict"].startswith("change")
    # different choices that moved some axes alike, which alone beat the default on both
    both = at(n_eigs=50, log=True)
    v = verdict({"A": tosca_pick, "B": both}, scores({tosca_pick: 0.9, both: 0.7}), scores({both: 0.8}))
    assert v["setting"] == labels[both]  # they agree on n_eigs=50 and log=True: both move, t stays
    v = verdict({"A": tosca_pick, "B": fifty}, scores({tosca_pick: 0.9, fifty: 0.6}), scores({fifty: 0.8}))
    assert v["setting"] == labels[fifty] and "n_eigs=50" in v["verdict"]
    # ... but not when the agreed axes alone lose to the default on one dataset
    v = verdict({"A": tosca_pick, "B": fifty}, scores({tosca_pick: 0.9, fifty: 0.4}), scores({fifty: 0.8}))
    assert v["setting"] is None and "does not beat the default" in v["verdict"]
    # no axis in common: keep
    v = verdict({"A": at(log=True), "B": at(n_eigs=100)}, scores({}), scores({}))
    assert v["setting"] is None and v["verdict"] == "keep (the directions differ)"
