"""Every descriptor tuned the same way: chosen on one dataset, reported on another.

    python run.py experiment=tuning          # TOSCA and SHREC'07, the synthetic set as a third source
    python run.py experiment=tuning_quick    # two synthetic sets (a smoke test, for CI)

Each descriptor's declared search space (``Descriptor.search_space``, overridable with
``+task.space.NAME.AXIS=[...]``) is computed on every dataset of ``task.datasets`` in one pass: each
(shape, operator spec) is solved once, for the largest eigenvalue and eigenvector counts the grid
asks of it (:mod:`specdesc.evaluation.tuning`). Then, for each descriptor and dataset:

* default: its defaults' scores;
* transferred: the setting of highest ``task.metric`` (mAP) on another dataset (``task.transfer``),
  scored here;
* oracle: the best setting on this dataset itself, an upper bound and never a result;
* the linear SVM by nested cross-validation (the setting and C chosen inside each outer training fold),
  with corrected resampled t-tests against the best descriptor;
* the sensitivity of mAP to each axis, one figure per descriptor;
* which setting both directions between the ``task.default_from`` datasets agree on.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np
from omegaconf import DictConfig, ListConfig

from specdesc import DESCRIPTORS, SpecdescError, plotting
from specdesc.evaluation import check_folds, corrected_resampled_t, holm
from specdesc.evaluation.classification import MAX_ITER
from specdesc.evaluation.tuning import (SCORES, choose_complete, fewest_failed, format_value, grid, nested_cv, profile,
                                        propose_default, score, search_space)
from specdesc.fitting import prepare_together
from specdesc.features import align

from ..config import compute, cv_splits, fit_on, fold_features, needs_fit, plain, vocabulary_of
from ..report import Report, fmt, refuse_single_groups, report_datasets

log = logging.getLogger(__name__)

SHOWN = ("mAP", "FT", "NN")


def _label(name: str) -> str:
    return DESCRIPTORS.label(name)


def run(cfg: DictConfig, outdir: Path) -> dict:
    refuse_single_groups(cfg, "tuning report", "runs on meshes")
    t0 = time.perf_counter()
    task = cfg.task
    names = list(task.descriptors or DESCRIPTORS.names())
    spaces = plain(task.get("space")) or {}
    unknown = sorted(set(spaces) - set(names))
    if unknown:
        raise SpecdescError(f"task.space names {', '.join(unknown)}, which the report does not tune "
                            f"(task.descriptors: {', '.join(names)})")
    grids, refused = {}, {}
    for n in names:  # every setting built and checked before any work
        grids[n], refused[n] = grid(n, override=spaces.get(n))
    metric = str(task.metric)
    if metric not in SCORES:
        raise SpecdescError(f"task.metric must be one of {', '.join(SCORES)}, got {metric!r}")
    results: dict = {"task": "tune", "descriptors": names, "metric": metric, "datasets": {}, "notes": [],
                     "grids": {n: [s.label for s in grids[n]] for n in names},
                     "refused": {n: [[s.label, why] for s, why in refused[n]] for n in names if refused[n]}}
    datasets = report_datasets(cfg, results, "tuning report")
    pairs = [(a, b) for a, b in (plain(task.transfer) or []) if a in datasets and b in datasets and a != b]
    rep = Report(outdir)
    rep.h("Every descriptor tuned the same way", 1)
    n_feat = sum(len({s.features for s in grids[n]}) for n in names)
    rep.p(f"`{task.command}`: {len(names)} descriptors, {sum(map(len, grids.values()))} settings of their declared "
          f"search spaces ({n_feat} feature sets; `Descriptor.search_space`), on {', '.join(datasets)}. Settings are "
          f"chosen by {metric} on one dataset and reported on another "
          + (", ".join(f"{a} -> {b}" for a, b in pairs) or "(no pair of datasets loaded)")
          + "; the oracle (the best setting on the reported dataset itself) is an upper bound, not a result.")
    scores, feats_by = {}, {}
    items = {s.features: s.build() for n in names for s in grids[n]}  # one descriptor per feature set
    fitted = [k for k, d in items.items() if needs_fit(d)]
    vspec = {**(plain(cfg.get("vocabulary")) or {}), **(plain(task.get("vocabulary")) or {})}
    for dname, ds in datasets.items():
        t1 = time.perf_counter()
        here, vocab = dict(items), None
        if fitted:  # each setting fitted on the vocabulary set, never on this dataset's database
            vocab = vocabulary_of(cfg, ds, dname, vspec, loaded=datasets)
            here.update(fit_on(cfg, {k: items[k] for k in fitted}, vocab))
            results.setdefault("vocabulary", {})[dname] = vocab.label
        feats = compute(cfg, here, dataset=ds, allow_empty=True, vocabulary=vocab)
        feats_by[dname] = feats
        scores[dname] = {n: [_score(feats[s.features], s.distance) for s in grids[n]] for n in names}
        results["datasets"][dname] = {"wall_time_s": round(time.perf_counter() - t1, 1), "n_shapes": len(ds),
                                      "scores": scores[dname]}
    chosen = {n: {d: choose_complete(scores[d][n], metric) for d in datasets} for n in names}
    results["chosen"] = {n: {d: grids[n][i].label if i is not None else None for d, i in c.items()}
                         for n, c in chosen.items()}
    _grid_section(rep, names, grids, refused, datasets, results)
    if results.get("vocabulary"):
        rep.p("The fitted descriptors' settings (" + ", ".join(_label(n) for n in names if needs_fit(grids[n][0].build()))
              + ") learnt their vocabulary for retrieval from " + "; ".join(
                  f"{v} on {d}" for d, v in results["vocabulary"].items()) + ", never from the database scored.")
    for dname in datasets:
        _scores_section(rep, dname, names, grids, scores, chosen, pairs, results)
    _chosen_section(rep, names, grids, chosen, datasets)
    cv_on = task.nested_cv  # true, false, or the datasets to run it on
    for dname, ds in datasets.items():
        if cv_on is True or (isinstance(cv_on, ListConfig) and dname in cv_on):
            _svm_section(cfg, rep, dname, ds, names, grids, scores, feats_by[dname], results, items)
    if task.figures:
        _sensitivity(rep, names, grids, scores, metric, spaces)
    _winners(rep, names, pairs, results)
    _defaults(rep, names, grids, scores, chosen, [d for d in (plain(task.default_from) or []) if d in datasets],
              results, metric)
    return rep.finish(results, "tuning report", t0)


def _score(fs, distance: str) -> dict:
    if fs.n_shapes < 2:
        return {"n_shapes": fs.n_shapes, "n_failed": fs.n_failed}
    return {**score(fs, distance), "n_shapes": fs.n_shapes, "n_failed": fs.n_failed}


def _cells(sc: dict | None) -> list[str]:
    if not sc or "mAP" not in sc:
        return ["failed"] + [""] * (len(SHOWN) - 1)
    star = "*" if sc.get("n_failed") else ""
    return [fmt(sc.get(k)) + star for k in SHOWN]


def _grid_section(rep, names, grids, refused, datasets, results) -> None:
    rep.h("The search spaces")
    rows = []
    for n in names:
        axes = [a for a, _ in grids[n][0].values]
        spans = {a: list(dict.fromkeys(_val(s, a) for s in grids[n])) for a in axes}
        rows.append([_label(n), "; ".join(f"{a}: {', '.join(v)}" for a, v in spans.items()) or "(none)",
                     str(len(grids[n])), str(len({s.features for s in grids[n]})), str(len(refused[n]))])
    rep.p("Each descriptor's grid, its Cartesian product (the defaults always in it); settings the descriptor "
          "refuses are left out (the count; `results.json` says why). Settings that differ only in distance share "
          "their features.")
    rep.table(["descriptor", "axes", "settings", "feature sets", "refused"], rows)
    rep.p("Time to compute every grid, each shape solved once per operator spec: " + ", ".join(
        f"{d} {r['wall_time_s']:.0f} s ({r['n_shapes']} shapes)" for d, r in results["datasets"].items()) + ".")


def _val(s, axis: str) -> str:
    return format_value(dict(s.values)[axis])


def _scores_section(rep, dname, names, grids, scores, chosen, pairs, results) -> None:
    sources = [a for a, b in pairs if b == dname]
    cols = ["descriptor", *[f"default {k}" for k in SHOWN]]
    for a in sources:
        cols += [f"from {a} {k}" for k in SHOWN]
    cols += [f"oracle {k}" for k in SHOWN]
    rows, out = [], {}
    for n in names:
        sc = scores[dname][n]
        row = [_label(n), *_cells(sc[0])]
        entry = {"default": sc[0]}
        for a in sources:
            i = chosen[n][a]
            row += _cells(sc[i] if i is not None else None)
            entry[f"from_{a}"] = {"setting": grids[n][i].label if i is not None else None,
                                  **(sc[i] if i is not None else {})}
        o = chosen[n][dname]
        row += _cells(sc[o] if o is not None else None)
        entry["oracle"] = {"setting": grids[n][o].label if o is not None else None, **(sc[o] if o is not None else {})}
        rows.append(row)
        out[n] = entry
    results["datasets"][dname]["retrieval"] = out
    rep.h(f"{dname}: default, transferred and oracle retrieval")
    rep.p(f"Euclidean unless the setting chose another distance. `*`: some shapes failed in that setting. The "
          f"oracle columns are tuned on {dname} itself: an upper bound, not a result.")
    rep.table(cols, rows)


def _chosen_section(rep, names, grids, chosen, datasets) -> None:
    rep.h("The settings each dataset chose")
    rep.p("Only the axes moved away from the default are named; `defaults`: the default won (ties keep it).")
    rows = [[_label(n), *[grids[n][chosen[n][d]].changed() if chosen[n][d] is not None else "none scored"
                          for d in datasets]] for n in names]
    rep.table(["descriptor", *[f"chosen on {d}" for d in datasets]], rows)


def _svm_section(cfg, rep, dname, ds, names, grids, scores, feats, results, items) -> None:
    task = cfg.task
    try:
        check_folds([r.label for r in ds], int(task.n_splits), ds.name or dname)
    except SpecdescError as exc:
        rep.p(f"No nested-CV table for {dname}: {exc}")
        return
    t1 = time.perf_counter()
    per = {}
    for n in names:  # the settings that fail on the fewest shapes, one matrix per feature set
        keys = list(dict.fromkeys(s.features for s, ok in zip(grids[n], fewest_failed(scores[dname][n])) if ok))
        per[n] = [k for k in keys if feats[k].n_shapes > 0]
    fixed = [k for n in names for k in per[n] if not needs_fit(items[k])]
    if not fixed:
        return
    aligned = dict(zip(fixed, align(*(feats[k] for k in fixed))))  # the same shapes in every row
    common = list(aligned[fixed[0]].names)
    wanted = {k: items[k] for n in names for k in per[n] if needs_fit(items[k])}
    folds = fold_features(cfg, wanted, ds) if wanted else {}  # fitted on each outer training fold
    for F in folds.values():
        common = [c for c in common if c in set(map(str, F.names))]
    aligned = {**{k: fs.subset(common) for k, fs in aligned.items()},
               **{k: F.restricted(common) for k, F in folds.items()}}
    if folds:  # every fitted setting's every outer fold in one pass over the shapes
        prepare_together([aligned[k] for k in folds], [tr for tr, _ in cv_splits(
            aligned[fixed[0]].labels, n_splits=int(task.n_splits), n_repeats=int(task.n_repeats), seed=int(task.seed))])
    y = aligned[fixed[0]].labels
    Cs = [float(c) for c in task.C_grid]
    out = {}
    for n in names:
        Xs = [aligned[k] if needs_fit(items[k]) else aligned[k].X for k in per[n]]
        out[n] = nested_cv(Xs, y, Cs=Cs, n_splits=int(task.n_splits), n_repeats=int(task.n_repeats),
                           inner_splits=int(task.inner_splits), seed=int(task.seed), scale=bool(task.scale),
                           n_jobs=int(cfg.compute.n_jobs))
        out[n]["settings"] = per[n]
    best = max(names, key=lambda n: out[n]["accuracy_mean"])
    tests = {}
    for n in names:
        if n != best:
            d = np.array(out[best]["fold_accuracies"]) - np.array(out[n]["fold_accuracies"])
            t, p = corrected_resampled_t(d, out[n]["test_over_train"])
            tests[n] = {"t": t, "p": p, "mean_difference": float(d.mean())}
    for n, ph in zip(tests, holm([t["p"] for t in tests.values()])):
        tests[n]["p_holm"] = ph
    rows = []
    for n in names:
        o = out[n]
        picks = [o["settings"][i] for i, _ in o["chosen"]]
        top = max(set(picks), key=picks.count)
        Cs_used = [c for _, c in o["chosen"]]
        tt = tests.get(n)
        rows.append([_label(n), f"{100 * o['accuracy_mean']:.2f}% +- {100 * o['accuracy_std']:.2f}",
                     _p(tt, "p"), _p(tt, "p_holm"),
                     f"{picks.count(top)}/{len(picks)}: {_short(top)}",
                     ", ".join(f"{c:g} x{Cs_used.count(c)}" for c in sorted(set(Cs_used))),
                     f"{o['n_capped']}/{o['n_fits']}"])
    res = results["datasets"][dname]
    res["nested_cv"] = {n: {**out[n], f"ttest_vs_{best}": tests.get(n)} for n in names}
    res["best_nested_cv"] = best
    res["nested_cv_time_s"] = round(time.perf_counter() - t1, 1)
    rep.h(f"{dname}: linear SVM, nested cross-validation", 3)
    fit_note = (" The fitted descriptors' settings are fitted anew on each outer training fold; that fold's inner "
                "cross-validation reads the same fit." if folds else "")
    rep.p(f"{len(y)} shapes held by every setting compared.{fit_note} Outer loop: {task.n_repeats} x {task.n_splits} stratified "
          f"folds; inside each training fold, a {task.inner_splits}-fold cross-validation chooses the setting and C "
          f"(of {', '.join(f'{c:g}' for c in Cs)}); only the outer accuracy is reported. p: corrected resampled t-test "
          f"against {_label(best)}, the best, on the same outer folds; Holm-adjusted over {len(tests)} comparisons. "
          f"Capped: the SVM fits (inner and outer) that stopped at libsvm's iteration cap ({MAX_ITER:,} per class "
          f"pair; unbounded, it can cycle forever on a degenerate pair) before its tolerance. "
          f"{res['nested_cv_time_s']:.0f} s.")
    rep.table(["descriptor", "outer accuracy", f"p vs {_label(best)}", "p (Holm)", "setting chosen most", "C chosen",
               "capped"], rows)


def _p(tt: dict | None, key: str) -> str:
    if tt is None:
        return ""
    return "equal on every fold" if not np.isfinite(tt[key]) else f"{tt[key]:.3g}"


def _short(features_key: str) -> str:
    """A feature key's settings (``name[a=1, b=2]`` -> ``a=1, b=2``)."""
    return features_key.split("[", 1)[1].rstrip("]") if "[" in features_key else features_key


def _sensitivity(rep, names, grids, scores, metric, spaces) -> None:
    rep.h("Sensitivity")
    rep.p(f"For each descriptor, {metric} along each axis of its space: at each value, the best over the other axes; "
          "one line per dataset; the dashed line marks the default.")
    for n in names:
        axes = [a for a, _ in grids[n][0].values]
        if not axes:
            continue
        space = search_space(n, spaces.get(n))
        panels = {a: {d: profile(grids[n], scores[d][n], a, metric, space.get(a)) for d in scores} for a in axes}
        marks = {a: _val(grids[n][0], a) for a in axes}
        rep.figure(plotting.sensitivity(panels, ylabel=metric, title=f"{_label(n)}: {metric} along each axis",
                                        marks=marks),
                   f"sensitivity_{n}.png", f"{_label(n)}: {metric} along each search axis, per dataset.")


def _winners(rep, names, pairs, results) -> None:
    rep.h("Which descriptor wins where, on transferred settings")
    lines = []
    for a, b in pairs:
        r = results["datasets"][b]["retrieval"]
        got = {n: r[n][f"from_{a}"].get("mAP") for n in names}
        order = sorted((n for n in names if got[n] is not None), key=lambda n: -got[n])
        line = f"- **{b}**, settings chosen on {a}: " + " > ".join(f"{_label(n)} {fmt(got[n], 3)}" for n in order)
        cv = results["datasets"][b].get("nested_cv")
        if cv:
            top = results["datasets"][b]["best_nested_cv"]
            line += f"; nested-CV SVM: {_label(top)} {100 * cv[top]['accuracy_mean']:.1f}%"
        lines.append(line + ".")
    rep.p("\n".join(lines) or "No pair of datasets was loaded.")


def _defaults(rep, names, grids, scores, chosen, sources, results, metric: str = "mAP") -> None:
    rep.h("Defaults on the evidence")
    if len(sources) < 2:
        rep.p("Needs two datasets in `task.default_from` that loaded; no verdict.")
        return
    a, b = sources[:2]
    rep.p(f"A setting becomes the proposed default where the two transfer directions agree: the choices on {a} and on "
          f"{b} are the same setting, other than the default; or, where they differ, the axes on which both left the "
          f"default for the same value, moved alone, beat the default by {metric} on both {a} and {b}. Scores: {a} "
          f"and {b} mAP / FT, default -> that setting.")
    rows, out = [], {}
    for n in names:
        ia, ib = chosen[n][a], chosen[n][b]
        v = propose_default(grids[n], ia, ib, scores[a][n], scores[b][n], metric)
        verdict, new = v.reason, v.setting
        cells = []
        for d in (a, b):
            s0 = scores[d][n][0]
            s1 = scores[d][n][new] if new is not None else None
            cells.append(f"{fmt(s0.get('mAP'), 3)} / {fmt(s0.get('FT'), 3)}" + (
                f" -> {fmt(s1.get('mAP'), 3)} / {fmt(s1.get('FT'), 3)}" if s1 else ""))
        rows.append([_label(n), grids[n][ia].changed() if ia is not None else "", grids[n][ib].changed()
                     if ib is not None else "", verdict, *cells])
        out[n] = {"verdict": verdict, "setting": grids[n][new].label if new is not None else None}
    results["defaults"] = out
    rep.table(["descriptor", f"chosen on {a}", f"chosen on {b}", "verdict", f"{a} mAP / FT", f"{b} mAP / FT"], rows)
