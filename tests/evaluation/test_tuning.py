"""Search spaces, choosing on one dataset, and nested cross-validation (specdesc.evaluation.tuning)."""

import numpy as np
import pytest

from specdesc import DESCRIPTORS, SpecdescError, describe
from specdesc.evaluation import cross_validate
from specdesc.evaluation.tuning import (DISTANCE, Setting, beats, choose, choose_complete, default_setting,
                                        fewest_failed, grid, nested_cv, profile, propose_default, search_space)
from specdesc.mesh.shapes import icosphere


@pytest.mark.parametrize("name", DESCRIPTORS.names())
def test_every_descriptor_declares_a_space_whose_settings_build(name):
    settings, refused = grid(name)
    cls = DESCRIPTORS.get(name)
    assert settings[0].default and settings[0].kwargs() == {k: v for k, v in settings[0].kwargs().items()}
    d0 = settings[0].build()
    assert d0 == cls(**settings[0].kwargs())
    assert d0.request() == cls().request()  # the default setting is the descriptor's defaults
    space = search_space(name)
    assert space, f"{name} declares no search space"
    n_product = int(np.prod([len(v) for v in space.values()]))
    has_default = any(s.label == settings[0].label for s in settings[1:])
    assert not has_default and sum(not s.default for s in settings) + len(refused) + 1 >= n_product
    assert len(settings) + len(refused) <= n_product + 1
    assert len({s.label for s in settings}) == len(settings)
    for s in settings:  # every value passes the parameter checks (types, ranges, choices)
        s.build().request()


def test_a_grid_is_the_product_with_the_default_first_and_refusals_apart():
    settings, refused = grid("cshapedna", {"n_eigs": [34, 66], "n_coeffs": [17, 33]})
    labels = [s.label for s in settings]
    assert labels == ["n_eigs=66, n_coeffs=33", "n_eigs=34, n_coeffs=17", "n_eigs=66, n_coeffs=17"]
    assert [s.label for s, _ in refused] == ["n_eigs=34, n_coeffs=33"] and "18 distinct" in refused[0][1]
    # a default outside the declared values is added, first
    settings, _ = grid("shapedna", {"n_eigs": [10, 20]})
    assert [s.kwargs()["n_eigs"] for s in settings] == [33, 10, 20] and settings[0].default


def test_overrides_replace_and_drop_axes_and_bad_axes_are_named():
    space = search_space("hks", {"n_eigs": [15, 30], "log": None})
    assert space["n_eigs"] == [15, 30] and "log" not in space and "t_min+t_max" in space
    with pytest.raises(SpecdescError, match="'n_eig' .*not one of its parameters"):
        search_space("hks", {"n_eig": [1, 2]})
    with pytest.raises(SpecdescError, match="coupled axis 't_min\\+t_max' must list 2 values"):
        search_space("hks", {"t_min+t_max": [0.1]})
    with pytest.raises(SpecdescError, match="needs a list of values"):
        search_space("hks", {"n_eigs": 15})
    settings, refused = grid("hks", {"n_eigs": [2.5]})  # a value of the wrong type is refused, with the reason
    assert len(settings) == 1 and len(refused) == 1 and "n_eigs" in refused[0][1] and "2.5" in refused[0][1]


def test_a_setting_sets_operator_parameters_and_its_distance_shares_features():
    settings, refused = grid("lesi", {"n_eigs": [20], "operator_params.t_rule": ["dmax", "median"]})
    med = next(s for s in settings if dict(s.values)["operator_params.t_rule"] == "median")
    d = med.build()
    assert d.n_eigs == 20 and d.request().operator_params["t_rule"] == "median"
    s, _ = grid("shapedna", {"n_eigs": [33], "normalize": ["reweight"], DISTANCE: ["euclidean", "wesd"]})
    assert [x.distance for x in s] == ["euclidean", "wesd"] and s[0].features == s[1].features
    # a spectral distance is refused where the values are not eigenvalues
    s, refused = grid("lesi", {"n_eigs": [33], DISTANCE: ["euclidean", "wesd"]})
    assert len(s) == 1 and "wesd is a distance between spectra" in refused[0][1]
    assert med.changed() == "n_eigs=20, operator_params.t_rule=median"
    assert default_setting("lesi", ["n_eigs", "operator_params.t_rule"]).changed() == "defaults"


def test_choose_takes_the_best_and_keeps_the_earliest_of_equals():
    assert choose([{"mAP": 0.5}, {"mAP": 0.7}, {"mAP": 0.7}]) == 1
    assert choose([{"mAP": 0.7}, {"mAP": 0.7}]) == 0
    assert choose([None, {"mAP": float("nan")}, {"mAP": 0.1}]) == 2
    assert choose([{"FT": 0.2, "mAP": 0.9}, {"FT": 0.3, "mAP": 0.1}], "FT") == 1
    with pytest.raises(SpecdescError, match="no setting has a mAP"):
        choose([None, {}])


def test_profile_is_the_best_score_at_each_value_in_the_space_order():
    settings, _ = grid("hks", {"n_eigs": [15, 50, 100], "log": [False, True]})
    # hand-made scores: mAP = n_eigs / 100 + (0.5 if log)
    scores = [{"mAP": s.kwargs()["n_eigs"] / 100 + 0.5 * s.kwargs()["log"]} for s in settings]
    assert profile(settings, scores, "n_eigs") == (["15", "50", "100"], [0.65, 1.0, 1.5])
    assert profile(settings, scores, "log", order=[False, True]) == (["False", "True"], [1.0, 1.5])
    assert profile(settings, scores, "n_eigs", order=[100, 50]) == (["100", "50", "15"], [1.5, 1.0, 0.65])
    assert profile(settings, scores, "log")[0] == ["False", "True"]  # in order of appearance, the default first


def test_the_hks_log_option_is_the_log_of_the_signature():
    m = icosphere(2)
    a = describe(m, "hks", n_eigs=15)
    b = describe(m, "hks", n_eigs=15, log=True)
    assert a.shape == b.shape and not np.allclose(a, b)
    # per-point values are positive; quantiles of the log are the log of the quantiles up to interpolation
    np.testing.assert_allclose(b, np.log(a), rtol=0, atol=1e-6 * np.abs(np.log(a)).max())


def _blobs(n_per=12, n_classes=3, dim=4, seed=0, sep=3.0):
    rng = np.random.default_rng(seed)
    y = np.repeat(np.arange(n_classes), n_per)
    signal = rng.normal(size=(n_classes, dim))[y] * sep + rng.normal(size=(len(y), dim))
    noise = rng.normal(size=(len(y), dim))
    return noise, signal, y


def test_nested_cv_with_one_setting_and_one_C_is_plain_cross_validation():
    _, X, y = _blobs(sep=0.6)
    plain = cross_validate(X, y, n_splits=4, n_repeats=2, seed=3, C=1.0)
    nested = nested_cv([X], y, Cs=[1.0], n_splits=4, n_repeats=2, inner_splits=3, seed=3)
    assert nested["fold_accuracies"] == plain["fold_accuracies"]  # the same outer folds, the same SVM
    assert nested["chosen"] == [(0, 1.0)] * 8


def test_nested_cv_chooses_the_informative_setting_inside_the_training_folds():
    noise, signal, y = _blobs()
    out = nested_cv([noise, signal], y, Cs=[1.0, 0.1], n_splits=3, n_repeats=2, inner_splits=3, seed=0)
    assert [i for i, _ in out["chosen"]] == [1] * 6
    assert out["accuracy_mean"] > 0.9 and len(out["fold_accuracies"]) == 6
    alone = cross_validate(noise, y, n_splits=3, n_repeats=2, seed=0)
    assert alone["accuracy_mean"] < 0.7  # the noise setting alone is near chance (1/3)
    with pytest.raises(SpecdescError, match="at least 2 folds"):
        nested_cv([signal], y, inner_splits=1, n_splits=3)


def test_setting_labels_read_like_the_grid():
    s = Setting("hks", (("n_eigs", 50), ("t_min+t_max", (0.003, 0.3)), ("log", True)))
    assert s.label == "n_eigs=50, t_min+t_max=(0.003, 0.3), log=True"
    assert s.kwargs() == {"n_eigs": 50, "t_min": 0.003, "t_max": 0.3, "log": True}
    assert s.changed() == "n_eigs=50, t_min+t_max=(0.003, 0.3), log=True"


def test_a_default_moves_where_both_directions_agree_on_a_setting_or_on_axes_that_beat_the_default():
    """The rule experiment=tuning applies (issue 33: it lived in the report, its test reached into a private
    name), called as a notebook would."""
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
        v = propose_default(settings, chosen["A"], chosen["B"], sc_a, sc_b, "mAP")
        return {"setting": None if v.setting is None else labels[v.setting], "verdict": v.reason}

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
    # the same choice on both, the default: keep; a missing choice: no verdict
    assert propose_default(settings, 0, 0, scores({}), scores({})).setting is None
    assert propose_default(settings, None, fifty, scores({}), scores({})).reason == "no score"


def test_only_the_settings_that_fail_on_the_fewest_shapes_are_compared():
    sc = [{"mAP": 0.5, "n_failed": 0}, {"mAP": 0.9, "n_failed": 2}, {"mAP": 0.6, "n_failed": 0}]
    assert fewest_failed(sc) == [True, False, True]
    assert choose_complete(sc) == 2  # 0.9 left shapes out: not compared
    assert choose_complete([{"n_failed": 0}, {"mAP": 0.9, "n_failed": 1}]) is None
    assert beats({"mAP": 0.6, "n_failed": 0}, {"mAP": 0.5, "n_failed": 0})
    assert not beats({"mAP": 0.6, "n_failed": 1}, {"mAP": 0.5, "n_failed": 0})  # higher on fewer shapes
    assert not beats({"mAP": 0.5}, {"mAP": 0.5}) and not beats({}, {"mAP": 0.5})
