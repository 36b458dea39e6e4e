"""The decisions the robustness benchmark draws from its cells (specdesc.evaluation.robustness), by hand."""

import pytest


# --- the verdicts the robustness benchmark draws (issue 33: they lived in the report) ------------------------
def _c(mAP, displacement=0.5, n_queries=4, n_failed=0):
    return {"mAP": mAP, "FT": mAP, "displacement": displacement, "n_queries": n_queries, "n_failed": n_failed}


def test_a_cell_with_no_value_makes_no_mean():
    from specdesc.evaluation.robustness import COMPLETE, FAILED, PARTIAL, cell_state, mean_over

    ok, part, gone = _c(0.8), _c(0.6, n_queries=3, n_failed=1), _c(float("nan"), n_queries=0, n_failed=4)
    assert [cell_state(c) for c in (ok, part, gone, None, {})] == [COMPLETE, PARTIAL, FAILED, FAILED, FAILED]
    assert mean_over([ok, part]) == (pytest.approx(0.7), PARTIAL)
    assert mean_over([ok, ok]) == (0.8, COMPLETE) and mean_over([ok, gone]) == (None, FAILED)
    assert mean_over([]) == (None, FAILED)


def test_the_triangulation_claim_by_hand():
    """LESI moves less than Shape-DNA at both strengths of remesh (0.1 < 0.9, 0.2 < 0.3) but not at strength 5
    of flips (0.4 > 0.3): the claim does not hold; its mAP is higher at 1 of 2 strengths of remesh."""
    from specdesc.evaluation.robustness import triangulation_verdict

    cells = {"remesh": {"LESI": {1: _c(0.9, 0.1), 5: _c(0.5, 0.2)}, "Shape-DNA": {1: _c(0.8, 0.9), 5: _c(0.6, 0.3)}},
             "flips": {"LESI": {1: _c(0.9, 0.1), 5: _c(0.9, 0.4)}, "Shape-DNA": {1: _c(0.8, 0.9), 5: _c(0.6, 0.3)}}}
    v = triangulation_verdict(cells, "LESI", ["Shape-DNA"], [1, 5])
    assert v["by_transformation"]["remesh"] == {"less_displaced_than": {"Shape-DNA": 2},
                                                "higher_mAP_than": {"Shape-DNA": 1}, "holds": True}
    assert v["by_transformation"]["flips"]["less_displaced_than"] == {"Shape-DNA": 1}
    assert v["holds"] is False and v["incomplete"] == []
    assert triangulation_verdict({"remesh": cells["remesh"]}, "LESI", ["Shape-DNA"], [1, 5])["holds"] is True
    cells["flips"]["Shape-DNA"][5] = _c(0.6, 0.3, n_queries=3, n_failed=1)  # one shape failed: no verdict
    v = triangulation_verdict(cells, "LESI", ["Shape-DNA"], [1, 5])
    assert v["holds"] is None and v["incomplete"] == ["Shape-DNA at flips 5"]


def test_the_output_size_remark_by_hand():
    """Means over strengths 1 and 5: d=33 (0.5+0.7)/2 = 0.6, d=66 0.62, d=100 0.625: the last step adds 0.005,
    under the 0.01 that counts, so a larger output does not help here; with the gain 0.001 it does."""
    from specdesc.evaluation.robustness import output_size_verdict

    by_d = {66: {1: _c(0.52), 5: _c(0.72)}, 33: {1: _c(0.5), 5: _c(0.7)}, 100: {1: _c(0.53), 5: _c(0.72)}}
    v = output_size_verdict(by_d, [1, 5])
    assert v["steps"] == [pytest.approx(0.02), pytest.approx(0.005)] and v["larger_d_better"] is False
    assert [v["by_d"][d]["mean_mAP"] for d in (33, 66, 100)] == [pytest.approx(x) for x in (0.6, 0.62, 0.625)]
    assert output_size_verdict(by_d, [1, 5], min_gain=0.001)["larger_d_better"] is True
    by_d[100][5] = _c(float("nan"), n_queries=0, n_failed=4)
    v = output_size_verdict(by_d, [1, 5])
    assert v["larger_d_better"] is None and v["incomplete"] == ["d = 100 at strength 5"]


def test_a_descriptors_benchmark_row_by_hand():
    """remesh: (0.8 + 0.6) / 2 = 0.7 and 0.6 at strength 5; noise: 0.9 and 0.5 -> 0.7, partial (a failed shape);
    every cell 0.7 partial; at strength 5 (0.6 + 0.5) / 2 = 0.55, partial. With a cell that has no value, no means."""
    from specdesc.evaluation.robustness import COMPLETE, FAILED, PARTIAL, benchmark_summary

    cells = {"remesh": {1: _c(0.8), 5: _c(0.6)}, "noise": {1: _c(0.9), 5: _c(0.5, n_queries=3, n_failed=1)}}
    row = benchmark_summary(cells, [1, 5], 5)
    assert row["by_transformation"]["remesh"] == {"mean": (pytest.approx(0.7), COMPLETE), "top": (0.6, COMPLETE)}
    assert row["by_transformation"]["noise"]["mean"] == (pytest.approx(0.7), PARTIAL)
    assert row["mean_mAP"] == pytest.approx(0.7) and row["mean_state"] == PARTIAL
    assert row["top_mAP"] == pytest.approx(0.55) and row["top_state"] == PARTIAL
    cells["noise"][1] = _c(float("nan"), n_queries=0, n_failed=4)
    row = benchmark_summary(cells, [1, 5], 5)
    assert row["mean_mAP"] is None and row["mean_state"] == FAILED and row["by_transformation"]["noise"]["top"][0] == 0.5


def test_the_point_cloud_claim_by_hand():
    """Mesh FT 0.80; clouds 0.78 at 1000 points (within 0.05) and 0.74 at 500 (0.06 below): not kept. The best
    other at 500 is GPS 0.70 (< 0.74), at 1000 Shape-DNA 0.79 (> 0.78): not the best at every size."""
    from specdesc.evaluation.robustness import point_cloud_claim

    v = point_cloud_claim(0.80, {500: 0.74, 1000: 0.78}, {"shapedna": {500: 0.60, 1000: 0.79},
                                                           "gps": {500: 0.70, 1000: 0.50}})
    assert v == {"keeps": False, "beats": False, "best_other": {500: ("gps", 0.70), 1000: ("shapedna", 0.79)}}
    v = point_cloud_claim(0.80, {500: 0.76, 1000: 0.80}, {"gps": {500: 0.70, 1000: None}})
    assert v["keeps"] and v["beats"] and v["best_other"][1000] == ("gps", 0.0)
    assert not point_cloud_claim(None, {500: 0.9}, {})["keeps"]
