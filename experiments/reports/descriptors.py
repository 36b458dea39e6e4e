"""Every registered descriptor side by side: retrieval, SVM, precision-recall and time per shape.

    python run.py experiment=descriptors          # TOSCA and SHREC'07
    python run.py experiment=descriptors_quick    # synthetic, a smoke test

For every dataset of ``task.datasets``: the retrieval table (NN, FT, ST, E, DCG, mAP) of every
descriptor (``task.descriptors``, default every registered one) with the distance each reads best
beside Euclidean (``task.distances``: WESD for eigenvalue sequences, chi2 for histograms), the
linear-SVM accuracy with a corrected resampled t-test against ``task.reference`` (LESI), Holm-adjusted, the
precision-recall curves, and the cold time per shape of each descriptor alone on a fixed sample of
shapes. All descriptors of a dataset are computed in one pass, so each (shape, operator) spectrum
is solved once, for the largest need among the descriptors that read it.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np
from omegaconf import DictConfig

from specdesc import DESCRIPTORS, SpecdescError, plotting
from specdesc.evaluation import METRIC_NAMES, RECALL_LEVELS, check_folds, classify, compare, holm, retrieve
from specdesc.fitting import prepare_together
from specdesc.features import align
from specdesc.pipeline import compute_features

from ..config import (MESH, compute, cv_splits, descriptor_for, fit_on, fold_features, needs_fit, plain, row_label, svm_kwargs,
                      vocabulary_of)
from ..report import Report, capped_note, fmt, refuse_single_groups, report_datasets

log = logging.getLogger(__name__)

COLUMNS = (*METRIC_NAMES, "mAP")


#: row -> how the report names it (set by :func:`run`: a fitted descriptor's row names its signature too)
_LABELS: dict[str, str] = {}


def _label(name: str) -> str:
    return _LABELS.get(name) or DESCRIPTORS.label(name)




def run(cfg: DictConfig, outdir: Path) -> dict:
    refuse_single_groups(cfg, "descriptor report", "runs on meshes (experiment=pointclouds is the point-cloud report)")
    t0 = time.perf_counter()
    task = cfg.task
    names = list(task.descriptors or DESCRIPTORS.names())
    ref = task.reference if task.reference in names else names[0]
    descs = {n: descriptor_for(n, MESH) for n in names}
    for key, v in (plain(task.get("variants")) or {}).items():  # more rows: key -> {name, params}
        if task.descriptors is None or v["name"] in names:
            descs[key] = descriptor_for(v["name"], MESH, **dict(v.get("params") or {}))
    names = list(descs)
    for d in descs.values():
        d.request()  # bad parameters fail before any work
    _LABELS.clear()
    _LABELS.update({n: row_label(d) for n, d in descs.items()})
    fitted = [n for n in names if needs_fit(descs[n])]
    extra = {n: dist for n, dist in (plain(task.get("distances")) or {}).items() if n in names}
    results: dict = {"task": "descriptors", "descriptors": names, "reference": ref, "datasets": {}, "notes": []}
    datasets = report_datasets(cfg, results, "descriptor report")
    rep = Report(outdir)
    rep.h("Spectral descriptors compared", 1)
    rep.p(f"`{task.command}`: {len(names)} descriptors, each with its defaults "
          f"(`python -m specdesc list`), on {', '.join(datasets)}. Retrieval with Euclidean distances"
          + (", and " + ", ".join(f"{_label(n)} also with {d}" for n, d in extra.items()) if extra else "")
          + f"; linear SVM, {task.n_repeats} x {task.n_splits}-fold stratified cross-validation, with a "
          f"two-tailed corrected resampled t-test against {_label(ref)} on the same folds (Holm-adjusted).")
    pr_panels = {}
    vspec = {**(plain(cfg.get("vocabulary")) or {}), **(plain(task.get("vocabulary")) or {})}
    for dname, ds in datasets.items():
        res = results["datasets"][dname] = {"retrieval": {}, "svm": {}, "seconds_per_shape": {}}
        here = dict(descs)
        vocab = None
        if fitted:  # fitted on the vocabulary set, never on this dataset's database
            vocab = vocabulary_of(cfg, ds, dname, vspec, loaded=datasets)
            tf = time.perf_counter()
            here.update(fit_on(cfg, {n: descs[n] for n in fitted}, vocab))
            res["vocabulary"] = vocab.label
            res["fit_time_s"] = round(time.perf_counter() - tf, 1)
            for n in fitted:  # each vocabulary saved beside the report
                here[n].save_state(outdir / "vocabularies" / f"{dname}_{n}.npz")
        t1 = time.perf_counter()
        feats = compute(cfg, here, dataset=ds, vocabulary=vocab)
        res["wall_time_s"] = round(time.perf_counter() - t1, 1)
        rows, lines = [], {}
        for n in names:
            entry, _ = retrieve(feats[n], "euclidean")
            res["retrieval"][n] = {"euclidean": entry}
            rows.append([_label(n), "euclidean", *[fmt(entry.get(k)) for k in COLUMNS],
                         f"{feats[n].n_shapes} ({feats[n].n_failed} failed)"])
            if n in extra:
                e2, _ = retrieve(feats[n], extra[n])
                res["retrieval"][n][extra[n]] = e2
                rows.append([_label(n), extra[n], *[fmt(e2.get(k)) for k in COLUMNS], ""])
            if "pr" in entry:
                lines[_label(n)] = (list(RECALL_LEVELS), entry["pr"])
        pr_panels[dname] = lines
        rep.h(f"{dname}: retrieval")
        rep.p(f"{(ds.description or dname).rstrip('.')}. All {len(names)} descriptors in one pass: {res['wall_time_s']:.0f} s "
              f"({cfg.compute.n_jobs} processes, the spectrum cache as it was).")
        rep.table(["descriptor", "distance", *COLUMNS, "shapes"], rows)
        if vocab is not None:
            rep.p(f"The fitted descriptors ({', '.join(_label(n) for n in fitted)}) learnt their vocabulary from "
                  f"{vocab.label}, never from these database shapes ({res['fit_time_s']:.0f} s: the vocabulary set's "
                  "samples, its spectra solved where not cached, and the k-means; the states in `vocabularies/`).")
        best = max(names, key=lambda n: max(e.get("mAP", -1) for e in res["retrieval"][n].values()))
        res["best_retrieval"] = best
        rep.p(f"Highest mAP on {dname}: {_label(best)}.")
        _svm_section(cfg, task, ds, dname, names, ref, feats, rep, res, descs)
        _timing(cfg, task, ds, dname, names, here, rep, res)
    if task.figures and pr_panels:
        rep.figure(plotting.curves(pr_panels, xlabel="recall", ylabel="precision", title="Precision-recall"),
                   "precision_recall.png", "Precision against recall (interpolated, averaged over queries), "
                                           "one panel per dataset, one line per descriptor (Euclidean).")
    _summary(names, rep, results)
    return rep.finish(results, "descriptor report", t0)


def _svm_section(cfg, task, ds, dname, names, ref, feats, rep: Report, res, descs) -> None:
    try:
        check_folds([r.label for r in ds], int(task.n_splits), ds.name or dname)
    except SpecdescError as exc:
        rep.p(f"No SVM table for {dname}: {exc}")
        return
    fixed = [n for n in names if not needs_fit(descs[n])]
    fsets = dict(zip(fixed, align(*(feats[n] for n in fixed))))  # the same shapes in every row
    common = list(fsets[fixed[0]].names)
    fitted = {n: descs[n] for n in names if needs_fit(descs[n])}
    for n, F in (fold_features(cfg, fitted, ds) if fitted else {}).items():  # fitted anew inside each training fold
        common = [c for c in common if c in set(map(str, F.names))]
        fsets[n] = F
    fsets = {n: (x.restricted(common) if needs_fit(descs[n]) else x.subset(common)) for n, x in fsets.items()}
    folded = [fsets[n] for n in names if needs_fit(descs[n])]
    if folded:  # every fitted descriptor's every fold in one pass over the shapes
        prepare_together(folded, [tr for tr, _ in cv_splits(folded[0].labels, **svm_kwargs(task))])
    rows, tests, capped = [], {}, {}
    for n in names:
        cv = classify(fsets[n], **svm_kwargs(task))
        capped[_label(n)] = (cv["n_capped"], len(cv["fold_accuracies"]))
        tt = compare(fsets[ref], fsets[n], **svm_kwargs(task)) if n != ref else None
        if tt is not None:
            tests[n] = tt
        res["svm"][n] = {"accuracy_mean": cv["accuracy_mean"], "accuracy_std": cv["accuracy_std"],
                         f"ttest_vs_{ref}": tt, "n_capped": cv["n_capped"]}
        rows.append([_label(n), f"{100 * cv['accuracy_mean']:.2f}% +- {100 * cv['accuracy_std']:.2f}",
                     "" if tt is None else f"{tt['p']:.3g}", ""])
    adjusted = dict(zip(tests, holm([tt["p"] for tt in tests.values()])))
    for n, row in zip(names, rows):
        if n in adjusted:
            row[-1] = f"{adjusted[n]:.3g}"
            tests[n]["p_holm"] = adjusted[n]
    rep.h(f"{dname}: linear-SVM classification", 3)
    fit_note = (f" The fitted descriptors ({', '.join(_label(n) for n in names if needs_fit(descs[n]))}) are fitted "
                "anew on each training fold, and describe its test fold with that fold's vocabulary."
                if any(needs_fit(descs[n]) for n in names) else "")
    rep.p(f"{len(common)} shapes held by every descriptor.{fit_note} p: corrected resampled t-test (Nadeau and "
          f"Bengio 2003) against {_label(ref)} on the same {task.n_repeats} x {task.n_splits} folds; Holm: adjusted "
          f"for the {len(tests)} comparisons." + (" " + capped_note(capped)).rstrip())
    rep.table(["descriptor", "accuracy", f"p vs {_label(ref)}", "p (Holm)"], rows)
    res["best_svm"] = max(res["svm"], key=lambda n: res["svm"][n]["accuracy_mean"])


def _timing(cfg, task, ds, dname, names, descs, rep: Report, res) -> None:
    """Each descriptor alone, cold (no cache), on one shape per class, the first of each."""
    n = int(task.get("timing_shapes_per_class") or 0)
    if n < 1:
        return
    sample = ds.subset(n_per_class=n)
    rows = []
    for name in names:
        t0 = time.perf_counter()
        fs = compute_features(sample, {name: descs[name]}, n_jobs=int(cfg.compute.n_jobs), cache=False,
                              progress=False)[name]
        per = (time.perf_counter() - t0) / max(len(sample), 1)
        res["seconds_per_shape"][name] = round(per, 3)
        rows.append([_label(name), f"{per:.2f}", f"{fs.n_shapes} ({fs.n_failed} failed)"])
    verts = [sample.load(r).n_verts for r in sample]
    rep.p(f"Time per shape, each descriptor alone and cold (spectrum solved, no cache), over {len(sample)} shapes "
          f"({n} per class, {int(np.median(verts)):,} vertices median), {cfg.compute.n_jobs} processes:")
    rep.table(["descriptor", "s / shape", "shapes"], rows)


def _summary(names, rep: Report, results) -> None:
    rep.h("Which descriptor wins where")
    lines = []
    for dname, res in results["datasets"].items():
        r = res["retrieval"]
        order = sorted(names, key=lambda n: -r[n]["euclidean"].get("mAP", -1))
        best = max(((n, dist, e.get("mAP", -1)) for n in names for dist, e in r[n].items()), key=lambda t: t[2])
        text = (f"- **{dname}**: by mAP (Euclidean) "
                + " > ".join(f"{_label(n)} {fmt(r[n]['euclidean'].get('mAP'), 3)}" for n in order)
                + f"; with its own distance, {_label(best[0])} ({best[1]}) {fmt(best[2], 3)}")
        if res["svm"]:
            top = max(v["accuracy_mean"] for v in res["svm"].values())
            tied = [n for n in names if n in res["svm"] and res["svm"][n]["accuracy_mean"] == top]
            text += f"; SVM: {', '.join(map(_label, tied))} {100 * top:.1f}%"
        lines.append(text + ".")
    rep.p("\n".join(lines))
