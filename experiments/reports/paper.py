"""Regenerate the LESI paper's tables and figures into one folder with a ``report.md``.

    python run.py experiment=paper

Table 1 (retrieval) and Table 2 (SVM accuracy with corrected resampled t-tests) beside the published
values; Figure 2 (a shape and its scaled copy: spectra, log spectra, normalized spectra);
Figures 3-4 (2-D PCA of every descriptor per dataset); Figures 5-7 (PCA under the robustness
perturbations), 8-10 (their distance matrices); Figure 11 (the reference descriptor's SVM confusion
matrix). McGill is used when ``task.mcgill_root`` points at it; otherwise the SVM runs on
``task.svm_dataset`` and the paper's McGill values are shown beside, labelled as a different dataset.

Which descriptors, datasets and perturbations, the published values (``task.published``), the
reference of the t-tests (``task.reference``) and what Figure 2 draws all come from the config
(``conf/task/paper.yaml``): the report names none of them.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np
from omegaconf import DictConfig

from specdesc import DESCRIPTORS, SpecdescError, build_descriptor, describe, plotting
from specdesc.evaluation import METRIC_NAMES, classify, compare, holm, retrieve
from specdesc.features import align
from specdesc.perturbations import describe_settings

from ..config import cache_from_cfg, compute, plain, svm_kwargs, sweep
from ..report import Report, capped_note, diff, fmt, picture_records, report_datasets

log = logging.getLogger(__name__)


def _refuse_single_groups(cfg: DictConfig) -> None:
    """The paper runs several descriptors and datasets: a single ``descriptor=`` or ``dataset=`` (or
    ``+perturbation=``) given with it would be silently ignored, so it is refused."""
    fixes = {"descriptor": "task.descriptors=[...] (and task.robustness.descriptors=[...])",
             "dataset": "task.datasets (e.g. ~task.datasets.shrec07) and task.robustness.dataset",
             "perturbation": "task.robustness.perturbations (composed from conf/perturbation)"}
    given = [g for g in fixes if cfg.get(g) is not None]
    rep = cfg.get("representation")
    if rep is not None and rep.name != "mesh":
        raise SpecdescError(f"the paper report runs on meshes, not representation={rep.name}: "
                            f"experiment=pointclouds is the point-cloud report")
    if given:
        raise SpecdescError(
            f"the paper report does not use the {' or '.join(given)} group (it runs several): choose with "
            + "; ".join(fixes[g] for g in given)
        )


def run(cfg: DictConfig, outdir: Path) -> dict:
    _refuse_single_groups(cfg)
    t0 = time.perf_counter()
    task = cfg.task
    names = list(task.descriptors)
    settings = plain(task.get("settings")) or {}  # the paper's own settings where a default moved on
    descs = {n: build_descriptor(n, setting=settings.get(n)) for n in names}  # bad parameters fail before any work
    rep = Report(outdir)
    rep.h("Bashiri et al., *An Application of Manifold Learning in Global Shape Descriptors*: regenerated", 1)
    rep.p("Every table and figure below was computed by specdesc from the meshes (`python run.py "
          "experiment=paper`). Published values stand beside ours with the difference (ours minus paper).")
    results: dict = {"task": "paper", "table1": {}, "table2": {}, "robustness": {}, "notes": []}
    datasets = report_datasets(cfg, results, "paper report")
    if task.get("thumbnails", True):
        _thumbnails(datasets, rep)
    feats = {dname: compute(cfg, descs, dataset=ds) for dname, ds in datasets.items()}
    _table1(task, names, datasets, feats, rep, results)
    _figures_pca(task, names, datasets, feats, rep)
    _table2(task, names, feats, rep, results)
    _figure2(cfg, task, datasets, rep, results)
    _robustness(cfg, task, names, descs, datasets, feats, rep, results)
    return rep.finish(results, "paper report", t0)


def _thumbnails(datasets, rep: Report) -> None:
    """One shape of each class of each dataset (its smallest file), drawn."""
    rep.h("The datasets")
    for dname, ds in datasets.items():
        recs = picture_records(ds, per_class=True)
        panels = {}
        for r in recs:
            try:
                panels[f"{r.label}: {r.name}"] = (ds.load(r), None)
            except SpecdescError as exc:
                panels[f"{r.label}: {r.name}"] = (None, f"unreadable: {exc.fault}")
        rep.figure(plotting.surfaces(panels, ncols=min(len(panels), 7), size=1.7, title=dname),
                   f"thumbnails_{dname}.png", f"{dname}: one shape of each of its {len(recs)} classes (the "
                                                f"smallest file of the class).")


def _published(task) -> tuple[dict, dict, dict]:
    """(dataset -> (the paper's dataset, its label)), Table 1's values, Table 2's, from ``task.published``."""
    pub = plain(task.get("published")) or {}
    stands = {d: (v["values"], v["label"]) for d, v in (pub.get("datasets") or {}).items()}
    return stands, pub.get("table1") or {}, pub.get("table2") or {}


def _table1(task, names, datasets, feats, rep: Report, results) -> None:
    """Table 1: retrieval beside the published values (datasets the paper has), and the others."""
    stands, table1, _ = _published(task)
    rep.h("Table 1: retrieval")
    in_paper, beyond = [], []
    for dname, fsets in feats.items():
        paper_key, paper_label = stands.get(dname, (None, None))
        results["table1"][dname] = {}
        for n in names:
            fs = fsets[n]
            entry, _ = retrieve(fs)
            ours = {k: entry.get(k) for k in METRIC_NAMES}
            ref = table1.get(paper_key, {}).get(n) if paper_key else None
            results["table1"][dname][n] = {**ours, "n_shapes": fs.n_shapes, "n_failed": fs.n_failed,
                                           "ci": entry.get("ci"), "paper": ref,
                                           "paper_dataset": paper_label if ref else None}
            cells = [fmt(ours[k]) + (f" ({fmt(ref[k])}, {diff(ours[k], ref[k])})" if ref else "") for k in METRIC_NAMES]
            shapes = f"{fs.n_shapes} ({fs.n_failed} failed)"
            if paper_key:
                in_paper.append([dname, DESCRIPTORS.label(n), *cells, shapes, paper_label if ref else "not in the paper"])
            else:
                beyond.append([dname, DESCRIPTORS.label(n), *cells, shapes])
    if in_paper:
        rep.p("The paper's McGill values stand beside McGill when `task.mcgill_root` gives it, else beside the "
              "McGill stand-in. " + " ".join(f"**{d}**: {datasets[d].description}." for d in datasets
                                             if d in stands))
        rep.table(["dataset", "descriptor", *[f"{k} (paper, diff)" for k in METRIC_NAMES], "shapes",
                   "paper's dataset"], in_paper)
    if beyond:
        rep.p("Datasets the paper does not use (no published values): "
              + " ".join(f"**{d}**: {datasets[d].description}." for d in datasets if d not in stands))
        rep.table(["dataset", "descriptor", *METRIC_NAMES, "shapes"], beyond)


def _figures_pca(task, names, datasets, feats, rep: Report) -> None:
    """Figures 3-4 (``task.pca_figures``: dataset -> figure number), and the same beyond the paper."""
    numbers = plain(task.get("pca_figures")) or {}
    for dname, fsets in feats.items():
        ds = datasets[dname]
        panels = {DESCRIPTORS.label(n): (fsets[n].X, fsets[n].labels) for n in names if fsets[n].n_shapes >= 2}
        fig_no = numbers.get(dname)
        what = f"Figure {fig_no}" if fig_no else "Beyond the paper"
        rep.figure(plotting.pca_grid(panels, title=f"2-D PCA of each descriptor on {dname}", classes=ds.classes),
                   f"fig{fig_no or ''}_pca_{dname}.png",
                   f"{what}: 2-D PCA projection of each descriptor on {dname} (colour and marker: class).")


def _table2(task, names, feats, rep: Report, results) -> None:
    """Table 2 and Figure 11: the linear SVM on the SVM dataset, each descriptor tested against the reference."""
    _, _, table2 = _published(task)
    svm_ds = "mcgill" if "mcgill" in feats else (task.svm_dataset if task.svm_dataset in feats else next(iter(feats)))
    rep.h("Table 2: linear-SVM classification")
    fsets = dict(zip(names, align(*(feats[svm_ds][n] for n in names))))  # the same shapes in every row
    ref_name = task.reference if task.get("reference") in names else names[0]
    ref_label = DESCRIPTORS.label(ref_name)
    svm = svm_kwargs(task)
    rows, ref_cv, tests, capped = [], None, {}, {}
    same = svm_ds == "mcgill"  # the published values are McGill's: a difference means something only there
    for n in names:
        cv = classify(fsets[n], **svm)
        tt = compare(fsets[ref_name], fsets[n], **svm) if n != ref_name else None
        if n == ref_name:
            ref_cv = cv
        if tt is not None:
            tests[n] = tt
        paper = table2.get(n)
        capped[DESCRIPTORS.label(n)] = (cv["n_capped"], len(cv["fold_accuracies"]))
        results["table2"][n] = {"accuracy_mean": cv["accuracy_mean"], "accuracy_std": cv["accuracy_std"],
                                "paper_mcgill": paper, f"ttest_vs_{ref_name}": tt, "n_capped": cv["n_capped"]}
        rows.append([DESCRIPTORS.label(n), f"{100 * cv['accuracy_mean']:.2f}% +- {100 * cv['accuracy_std']:.2f}",
                     f"{paper:.2f}%" if paper is not None else "",
                     *([f"{100 * cv['accuracy_mean'] - paper:+.2f}" if paper is not None else ""] if same else []),
                     "" if tt is None else f"{tt['p']:.3g}", ""])
    adjusted = dict(zip(tests, holm([tt["p"] for tt in tests.values()])))
    for n, row in zip(names, rows):
        if n in adjusted:
            row[-1] = f"{adjusted[n]:.3g}"
            results["table2"][n][f"ttest_vs_{ref_name}"]["p_holm"] = adjusted[n]
    label = {"mcgill": "McGill",
             "shrec07_mcgill": "shrec07_mcgill, the McGill stand-in (the paper's values are McGill's)"}.get(
        svm_ds, f"{svm_ds} (the paper's values are for McGill, a different dataset)")
    rep.p(f"Dataset: {label}; {fsets[names[0]].n_shapes} shapes; {task.n_repeats} x {task.n_splits}-fold stratified "
          f"cross-validation; linear SVM{' on standardized features' if task.scale else ''}. The p-value is a "
          f"two-tailed corrected resampled t-test (Nadeau and Bengio 2003) of {ref_label} against each "
          f"descriptor on the same {task.n_repeats} x {task.n_splits} folds, whose overlapping training sets the "
          f"plain paired t-test ignores; *Holm*: adjusted for the {len(tests)} comparisons (Holm 1979)."
          + ("" if same else " The paper's accuracies are McGill's, another dataset than this one: they are "
                             "shown for reference, with no difference column.") + (" " + capped_note(capped)).rstrip())
    rep.table(["descriptor", "accuracy (ours)", "accuracy (paper, McGill)" if same else
               "accuracy (paper, on McGill: another dataset)", *(["diff (points)"] if same else []),
               f"p vs {ref_label}", "p (Holm)"], rows)
    rep.figure(plotting.confusion(ref_cv["confusion"], ref_cv["classes"],
                                  title=f"{ref_label} linear-SVM confusion on {svm_ds}"),
               "fig11_confusion.png", f"Figure 11: confusion matrix of the linear SVM on {ref_label} "
                                      f"descriptors ({svm_ds}; rows: true class, fractions of the row).")


def _figure2(cfg, task, datasets, rep: Report, results) -> None:
    """Figure 2: one shape and its copy scaled by ``factor``, the spectra of ``task.figure2.rows``."""
    rep.h("Figure 2: what a uniform scaling does to each spectrum")
    f2 = task.figure2
    try:
        if f2.dataset not in datasets:
            raise SpecdescError(f"dataset {f2.dataset} is not among the report's datasets")
        ds2 = datasets[f2.dataset]
        rec = next(r for r in ds2 if r.label == f2.label) if f2.get("label") else ds2.records()[0]
        mesh = ds2.load(rec)
        factor = float(f2.factor)
        small = mesh.with_verts(mesh.verts * factor)
        cache = cache_from_cfg(cfg)
        rows2, stats = {}, {"shape": rec.name, "factor": factor}
        for row in plain(f2.rows):
            d = build_descriptor(row["descriptor"], **(row.get("params") or {}))
            a, b = describe(mesh, d, cache=cache), describe(small, d, cache=cache)
            rows2[row["title"]] = (a, b)
            stats[f"{row['descriptor']}_max_rel_change"] = float(np.max(np.abs(b - a) / a))
            stats[f"{row['descriptor']}_mean_ratio"] = float(np.mean(b / a))
        results["figure2"] = stats
        what = "; ".join(f"{row['title']}: the scaled copy's values over the original's {stats[row['descriptor'] + '_mean_ratio']:.3f} "
                         f"on average, and {stats[row['descriptor'] + '_max_rel_change']:.1e} at most away from 1 "
                         f"(a scale-invariant row has ratios of 1, so both read 1 and 0)" for row in plain(f2.rows))
        rep.figure(plotting.scale_spectra(rows2, factor=factor,
                                          title=f"{rec.name} ({f2.dataset}) and its copy scaled by {factor:g}"),
                   "fig2_scale.png",
                   f"Figure 2: spectra of {rec.name} (blue) and of its copy scaled by {factor:g} (red): raw, "
                   f"logarithm, and log-normalized, one row per descriptor. {what}; 1/{factor:g}^2 = "
                   f"{1 / factor ** 2:.3f}. {f2.get('note') or ''}".strip())
    except (SpecdescError, StopIteration) as exc:
        results["notes"].append(f"figure 2 skipped: {exc}")


def _robustness(cfg, task, names, descs, datasets, feats, rep: Report, results) -> None:
    """Figures 5-10: PCA and distance matrices under each of ``task.robustness.perturbations``."""
    rob_name = task.robustness.dataset
    rep.h(f"Robustness on {rob_name}: Figures 5-10")
    if rob_name not in datasets:
        results["notes"].append(f"robustness skipped: dataset {rob_name} not available")
        return
    base = datasets[rob_name]
    rob_names = list(task.robustness.descriptors)
    pinned = plain(task.get("settings")) or {}
    rob_descs = {n: descs.get(n) or build_descriptor(n, setting=pinned.get(n)) for n in rob_names}
    clean = feats[rob_name] if set(rob_names) <= set(names) else None
    table_rows = []
    perturbations = list(task.robustness.perturbations)
    fig_pca, fig_dist = (int(x) for x in task.robustness.get("first_figures", (5, 8)))
    for i, pname in enumerate(perturbations):
        pcfg = task.robustness.perturbations[pname]
        swept = sweep(cfg, base, rob_descs, pcfg, clean=clean)
        clean = swept["clean"]
        pca_panels, dist_panels = {}, {}
        for tag, pf in swept.items():
            if tag == "clean" and i > 0:
                continue  # the clean rows once, before the first perturbation's
            for n in rob_names:
                fs = pf[n]
                entry, D = retrieve(fs)
                results["robustness"].setdefault(n, {})[tag] = {k: entry[k] for k in METRIC_NAMES if k in entry} | (
                    {} if tag == "clean" else {"n_shapes": fs.n_shapes, "n_failed": fs.n_failed})
                if D is None:
                    continue
                table_rows.append([DESCRIPTORS.label(n), tag, fmt(entry["NN"]), fmt(entry["FT"]), fmt(entry["ST"]),
                                   f"{fs.n_shapes}" if tag == "clean" else f"{fs.n_shapes} ({fs.n_failed} failed)"])
                if tag != "clean":
                    pca_panels[f"{DESCRIPTORS.label(n)}, {tag}"] = (fs.X, fs.labels)
                    dist_panels[f"{DESCRIPTORS.label(n)}, {tag}"] = (D, fs.labels)
        what = describe_settings(pcfg.name, plain(pcfg.settings))
        rep.figure(plotting.pca_grid(pca_panels, title=f"2-D PCA on {rob_name} under {pname}",
                                     classes=base.classes, ncols=len(rob_names)),
                   f"fig{fig_pca + i}_pca_{pname}.png",
                   f"Figure {fig_pca + i}: 2-D PCA of each descriptor (columns) on {rob_name} under {what}.")
        rep.figure(plotting.distance_grid(dist_panels, title=f"Distance matrices on {rob_name} under {pname}",
                                          classes=base.classes, ncols=len(rob_names)),
                   f"fig{fig_dist + i}_distances_{pname}.png",
                   f"Figure {fig_dist + i}: Euclidean distance matrices of each descriptor (columns; shapes "
                   f"grouped by class) on {rob_name} under {what}.")
    rep.p("Retrieval under each perturbation (the paper shows these as figures only):")
    rep.table(["descriptor", "perturbation", "NN", "FT", "ST", "shapes"], table_rows)
