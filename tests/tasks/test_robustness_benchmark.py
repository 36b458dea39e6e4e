"""The SHREC'10 protocol (transformed queries against the clean database, normalized displacement)
and the robustness benchmark end to end."""

from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from specdesc.evaluation import against_clean, displacement, within_class_scale
from experiments.runner import run
from specdesc import SpecdescError
from specdesc.features import FeatureSet

CONF = Path(__file__).resolve().parents[2] / "conf"


def cfg_with(overrides):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose(config_name="config", overrides=overrides)


def _fs(X, names, labels):
    return FeatureSet("d", {}, np.asarray(X, dtype=float), np.asarray(names), np.asarray(labels))


def test_displacement_is_divided_by_the_median_within_class_distance():
    # class a: 0 and 1 (distance 1); class b: 10, 13, 14 (distances 3, 4, 1): median of 1, 3, 4, 1 = 2
    clean = _fs([[0.0], [1.0], [10.0], [13.0], [14.0]], ["p", "q", "r", "s", "u"], list("aabbb"))
    assert within_class_scale(clean) == 2.0
    moved = _fs([[0.5], [13.0], [7.0]], ["p", "s", "r"], list("abb"))  # by 0.5, 0 and 3
    np.testing.assert_allclose(displacement(clean, moved), [0.25, 0.0, 1.5])


def test_against_clean_ranks_every_clean_shape_its_own_among_them():
    clean = _fs([[0.0], [1.0], [10.0], [11.0]], ["p", "q", "r", "s"], list("aabb"))
    # p' lands next to r (wrong class); r' stays near its own
    moved = _fs([[9.9], [10.2]], ["p", "r"], list("ab"))
    e = against_clean(clean, moved)
    # p': ranking r, s, q, p -> relevant at ranks 3, 4: NN 0, FT (r = 2) 0, AP (1/3 + 2/4) / 2
    # r': ranking r, s, q, p -> relevant at ranks 1, 2: NN 1, FT 1, AP 1
    assert e["NN"] == 0.5 and e["FT"] == 0.5
    assert e["mAP"] == pytest.approx(((1 / 3 + 2 / 4) / 2 + 1) / 2)
    assert e["self_match"] == 0.5
    assert e["displacement"] == pytest.approx(np.mean([9.9, 0.2]) / 1.0)
    empty = against_clean(clean, _fs(np.zeros((0, 1)), [], []))
    assert empty["n_queries"] == 0 and np.isnan(empty["mAP"])


def test_the_quick_benchmark_end_to_end(tmp_path):
    cfg = cfg_with(["experiment=robustness_benchmark_quick", f"paths.cache={tmp_path / 'c'}", "compute.n_jobs=1",
                    "dataset.params.n_classes=3", "dataset.params.per_class=3", "compute.prefetch=[]"])
    res = run(cfg, tmp_path / "out")
    text = (tmp_path / "out" / "report.md").read_text()
    for needle in ("mAP, mean over the strengths", "mAP at strength 5", "The triangulation claim",
                   "LESI's output size under sampling", "GPS: the area measure", "Failures"):
        assert needle in text
    t = list(cfg.task.transformations)
    assert len(t) == 11
    names = {"noise5": "noise", "scale5": "scale"}
    assert set(res["cells"]) == {names.get(x, x) for x in t}
    for x in res["cells"]:
        assert (tmp_path / "out" / "figures" / f"map_{x}.png").is_file()
    assert (tmp_path / "out" / "figures" / "transformations.png").stat().st_size > 20_000  # every one, drawn
    assert "What the transformations do" in text
    assert set(res["cells"]["sampling"]) >= {"LESI d=66", "LESI d=100"}
    assert "LESI d=66" not in res["cells"]["holes"]
    assert set(res["cells"]["holes"]["LESI"]) == {1, 5}
    cell = res["cells"]["scale"]["Shape-DNA (normalized)"][5]
    assert cell["displacement"] < 1e-6  # scale-invariant: not moved by a factor 4
    assert res["cells"]["scale"]["Shape-DNA"][5]["displacement"] > 1  # Shape-DNA is not
    # a verdict, or none because a cell of the claim has failures (remesh refuses a few of the coiled tubes: its
    # surface would be more than 1.5 target edges from the input); never a verdict from incomplete cells
    holds = res["triangulation_claim_holds"]
    remesh_failed = any(c["n_failed"] for by_s in res["cells"]["remesh"].values() for c in by_s.values())
    assert isinstance(holds, bool) if not remesh_failed else holds is None
    lines = (tmp_path / "out" / "cells.csv").read_text().splitlines()
    assert lines[0].startswith("transformation,strength,descriptor,NN,FT,mAP")
    # a cell where every shape failed is recorded, not fatal: 2.5% of a tube of ~1,000 vertices is too few
    # for cShape-DNA's 66 eigenvalues
    s5 = res["cells"]["sampling"]["cShape-DNA"][5]
    assert s5["n_queries"] + s5["n_failed"] == 9 and s5["n_failed"] > 0
    assert "asked for 66 nonzero eigenvalues" in s5["failures"][0]["error"] and "nonzero eigenvalues" in text
    # the cells' descriptors share solves: the ones that fit a small mesh are never failed by one that does not
    # (GPS needs 15 eigenpairs; the tubes sampled to 2.5% keep 26-30 vertices; a shape the transformation
    # itself could not make fails at load, for every descriptor)
    gps = res["cells"]["sampling"]["GPS"][5]["failures"]
    assert all(f["stage"] == "load" for f in gps), gps
    assert res["summary"]["cShape-DNA"]["mean_state"] in ("with failures", "failed")  # flagged, not averaged silently
    # trial finding 13: the preset's tubes are coiled, so that topology welds every one of them (on planar
    # tubes it found "0 pairs of vertices to weld" on all, and every row's "all" was incomplete)
    for label, by_s in res["cells"]["topology"].items():
        assert all(by_s[s]["n_failed"] == 0 and by_s[s]["n_queries"] == 9 for s in (1, 5)), (label, by_s)


def test_the_bags_learn_from_clean_shapes_and_face_their_signatures(tmp_path):
    cfg = cfg_with(["experiment=robustness_bags_quick", f"paths.cache={tmp_path / 'c'}", "compute.n_jobs=1",
                    "dataset.params.n_classes=2", "dataset.params.per_class=3", "task.transformations=[noise5,holes]",
                    "compute.prefetch=[]"])
    res = run(cfg, tmp_path / "out")
    assert res["vocabulary"]["on"] == "the 6 clean synthetic shapes"
    assert set(res["vocabulary"]["fitted"]) == {"BoF (HKS)", "SS-BoF (HKS)", "BoF (WKS)"}
    bags = res["bags_against_signatures"]
    assert {k: v["against"] for k, v in bags.items()} == {"BoF (HKS)": "HKS", "SS-BoF (HKS)": "HKS", "BoF (WKS)": "WKS"}
    for bag, v in bags.items():
        for t, diff in v["by_transformation"].items():  # the bag's mean mAP minus its signature's, from the cells
            mean = lambda label: np.mean([res["cells"][t][label][s]["mAP"] for s in (1, 5)])
            assert diff == pytest.approx(mean(bag) - mean(v["against"]), abs=1e-4)
    assert "Do the bags beat their signature's quantiles?" in (tmp_path / "out" / "report.md").read_text()
    assert (tmp_path / "out" / "vocabularies" / "SS_BoF_HKS.npz").is_file()
    with pytest.raises(SpecdescError, match="not from a split"):
        run(cfg_with(["experiment=robustness_bags_quick", "task.vocabulary.source=split"]), tmp_path / "o2")


def test_the_benchmark_refuses_what_it_would_ignore(tmp_path):
    with pytest.raises(SpecdescError, match="task.descriptors"):
        run(cfg_with(["experiment=robustness_benchmark_quick", "descriptor=gps"]), tmp_path)
    with pytest.raises(SpecdescError, match="unknown transformation 'warp'"):
        run(cfg_with(["experiment=robustness_benchmark_quick", "task.transformations=[warp]"]), tmp_path)
    with pytest.raises(SpecdescError, match="not strengths"):
        run(cfg_with(["experiment=robustness_benchmark_quick", "task.transformations=[noise]"]), tmp_path)


# --- incomplete cells (issue 22, finding 4) ---------------------------------------------------------
def _cell(mAP, n_queries=4, n_failed=0, displacement=0.5):
    return {"mAP": mAP, "FT": mAP, "n_queries": n_queries, "n_failed": n_failed, "displacement": displacement}


def test_a_mean_over_a_failed_cell_is_not_a_mean():
    from experiments.reports.robustness_benchmark import FAILED, OK, PARTIAL, flagged, state, summary  # the library's

    ok, part, gone = _cell(0.8), _cell(0.6, n_queries=3, n_failed=1), _cell(float("nan"), n_queries=0, n_failed=4)
    assert [state(c) for c in (ok, part, gone, None)] == [OK, PARTIAL, FAILED, FAILED]
    assert summary([ok, ok]) == (0.8, OK)
    assert summary([ok, part]) == (pytest.approx(0.7), PARTIAL)
    assert summary([ok, gone]) == (None, FAILED)  # "mean over strengths 1, 5" was strength 1 alone
    assert flagged(*summary([ok, part]), mean=True) == "0.7000*"
    assert flagged(*summary([ok, gone]), mean=True) == "incomplete" and flagged(None, FAILED) == "failed"


def test_no_verdict_is_drawn_from_incomplete_cells(tmp_path):
    from experiments.report import Report
    from experiments.reports.robustness_benchmark import _output_size, _triangulation

    strengths = [1, 5]
    rows = {"LESI": {"name": "lesi", "params": {}}, "LESI d=66": {"name": "lesi", "params": {"n_eigs": 66}},
            "Shape-DNA": {"name": "shapedna", "params": {}}}
    clean = {k: {"mAP": 0.9} for k in rows}
    cells = {"sampling": {"LESI": {1: _cell(0.5), 5: _cell(float("nan"), 0, 4)},
                          "LESI d=66": {1: _cell(0.6), 5: _cell(0.4)}, "Shape-DNA": {1: _cell(0.7), 5: _cell(0.6)}},
             "remesh": {"LESI": {1: _cell(0.5, displacement=0.1), 5: _cell(0.5, n_queries=3, n_failed=1)},
                        "Shape-DNA": {1: _cell(0.5, displacement=0.9), 5: _cell(0.4, displacement=0.9)}}}
    results = {"cells": cells, "clean": clean}
    rep = Report(tmp_path)
    _output_size(results, rows, strengths, rep, descriptor="lesi", transformation="sampling")
    _triangulation(results, list(rows), strengths, rep, descriptor="lesi", against=["shapedna"],
                   transformations=["remesh", "flips"])
    text = "\n".join(rep.parts)
    assert results["lesi_sizes"]["larger_d_better"] is None and "d = 33 at strength 5" in text
    assert results["triangulation_claim_holds"] is None
    assert text.count("**No verdict**") == 2 and "does not hold" not in text and "holds here" not in text


def test_a_benchmark_that_would_fill_the_disk_stops_before_the_clean_shapes(tmp_path, monkeypatch):
    import shutil
    from collections import namedtuple

    from specdesc.mesh.io import write_mesh
    from specdesc.mesh.shapes import icosphere
    from specdesc.spectrum.compute import solve_counts

    for cls in ("a", "b"):
        (tmp_path / "shapes" / cls).mkdir(parents=True)
        for i in range(2):
            write_mesh(icosphere(3), tmp_path / "shapes" / cls / f"s{i}.off")
    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda p: usage(10 ** 9, 10 ** 9, 100_000))
    cfg = cfg_with(["experiment=robustness_benchmark", "task.strengths=[1,5]", "dataset=folder",
                    f"dataset.params.root={tmp_path / 'shapes'}",
                    f"paths.cache={tmp_path / 'c'}", "compute.n_jobs=1"])
    before = dict(solve_counts())
    with pytest.raises(SpecdescError, match=r"the robustness benchmark on folder \(22 cells\) would add about .* only 97.7 KB"):
        run(cfg, tmp_path / "out")
    assert solve_counts() == before
