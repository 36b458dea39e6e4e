"""Regenerate the LESI paper's tables and figures into one folder with a ``report.md``.

    python run.py experiment=paper

Table 1 (retrieval) and Table 2 (SVM accuracy with paired t-tests) beside the published values;
Figure 2 (a shape and its 0.7-scaled copy: spectra, log spectra, normalized spectra for LESI and
Shape-DNA); Figures 3-4 (2-D PCA of every descriptor per dataset); Figures 5-7 (PCA under noise,
random scale, 20% downsampling); Figures 8-10 (the distance matrices of the same); Figure 11 (the
LESI SVM confusion matrix). McGill is used when ``task.mcgill_root`` points at it; otherwise the
SVM runs on SHREC'07 and the paper's McGill values are shown beside, labelled as a different
dataset.

The report is composed from the tasks' own functions (:func:`experiments.retrieval.evaluate`,
:func:`experiments.classification.classify` and ``compare``, :func:`experiments.robustness.sweep`);
its datasets and perturbations are the ``conf/dataset`` and ``conf/perturbation`` configs, placed
under ``task.datasets`` and ``task.robustness.perturbations`` by ``conf/task/paper.yaml``'s
defaults list.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np
from omegaconf import DictConfig

from specdesc import SpecdescError, build_descriptor, describe, plotting
from specdesc.features import align
from specdesc.evaluation import METRIC_NAMES, holm

from .classification import classify, compare
from .report import Report
from .report import diff as _diff
from .report import fmt as _fmt
from .common import cache_from_cfg, compute, load_task_datasets, plain, write_json
from .retrieval import evaluate
from .robustness import sweep

log = logging.getLogger(__name__)

NAMES = {"shapedna": "Shape-DNA", "shapedna_normalized": "Shape-DNA (normalized)", "cshapedna": "cShape-DNA",
         "gps": "GPS", "lesi": "LESI", "heat_trace": "heat trace", "hks": "HKS", "sihks": "SI-HKS", "wks": "WKS",
         "diffusion_map": "diffusion map", "lle": "LLE", "isomap": "Isomap"}

#: Bashiri et al., Table 1 (retrieval), per dataset and descriptor
PAPER_TABLE1 = {
    "tosca": {
        "shapedna": {"NN": 1.0000, "FT": 0.8091, "ST": 0.9391, "E": 0.4486, "DCG": 0.9584},
        "cshapedna": {"NN": 0.9474, "FT": 0.7748, "ST": 0.8984, "E": 0.4748, "DCG": 0.9241},
        "gps": {"NN": 0.4868, "FT": 0.4244, "ST": 0.6320, "E": 0.3614, "DCG": 0.6787},
        "lesi": {"NN": 0.8684, "FT": 0.8456, "ST": 0.9430, "E": 0.4860, "DCG": 0.9244},
    },
    "mcgill": {
        "shapedna": {"NN": 0.7922, "FT": 0.3452, "ST": 0.4977, "E": 0.3411, "DCG": 0.7192},
        "cshapedna": {"NN": 0.7882, "FT": 0.3943, "ST": 0.5483, "E": 0.3852, "DCG": 0.7470},
        "gps": {"NN": 0.3843, "FT": 0.2508, "ST": 0.4066, "E": 0.2588, "DCG": 0.6020},
        "lesi": {"NN": 0.9647, "FT": 0.7046, "ST": 0.8739, "E": 0.6644, "DCG": 0.9251},
    },
}
#: dataset -> (the paper's dataset whose values it stands beside, how the report labels that)
PAPER_DATASET = {"tosca": ("tosca", "TOSCA"), "mcgill": ("mcgill", "McGill"),
                 "shrec07_mcgill": ("mcgill", "McGill (stand-in: SHREC'07's 7 McGill classes)")}
#: Bashiri et al., Table 2 (linear SVM, McGill, 10-fold CV x 3), accuracy in percent
PAPER_TABLE2 = {"shapedna": 21.02, "shapedna_normalized": 90.60, "cshapedna": 71.37, "gps": 50.11, "lesi": 95.69}


def _refuse_single_groups(cfg: DictConfig) -> None:
    """The paper runs several descriptors and datasets: a single ``descriptor=`` or ``dataset=`` (or
    ``+perturbation=``) given with it would be silently ignored, so it is refused."""
    fixes = {"descriptor": "task.descriptors=[lesi,gps] (and task.robustness.descriptors=[...])",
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


def _describe_perturbation(pname: str, settings: list[dict]) -> str:
    if pname == "noise":
        return "noise along normals (rows: levels " + ", ".join(f"{100 * s['level']:g}%" for s in settings) + ")"
    if pname == "scale":
        return "a random scale factor per shape from {" + ", ".join(f"{f:g}" for f in settings[0]["factors"]) + "}"
    if pname == "downsample":
        return f"downsampling to {100 * settings[0]['fraction']:g}% of the vertices"
    return pname


def run(cfg: DictConfig, outdir: Path) -> dict:
    _refuse_single_groups(cfg)
    t0 = time.perf_counter()
    task = cfg.task
    names = list(task.descriptors)
    descs = {n: build_descriptor(n) for n in names}
    for d in descs.values():
        d.request()  # bad parameters fail before any work
    rep = Report(outdir)
    rep.h("Bashiri et al., *An Application of Manifold Learning in Global Shape Descriptors*: regenerated", 1)
    rep.p("Every table and figure below was computed by specdesc from the meshes (`python run.py "
          "experiment=paper`). Published values stand beside ours with the difference (ours minus paper).")
    results: dict = {"task": "paper", "table1": {}, "table2": {}, "robustness": {}, "notes": []}
    datasets = load_task_datasets(cfg, results["notes"])
    if not datasets:
        raise SpecdescError("no dataset available for the paper report: " + "; ".join(results["notes"]))

    # --- Table 1 and Figures 3-4 -------------------------------------------------------------------
    feats = {dname: compute(cfg, descs, dataset=ds) for dname, ds in datasets.items()}
    rep.h("Table 1: retrieval")
    in_paper, beyond = [], []
    for dname, fsets in feats.items():
        paper_key, paper_label = PAPER_DATASET.get(dname, (None, None))
        results["table1"][dname] = {}
        for n in names:
            fs = fsets[n]
            entry, _ = evaluate(fs)
            ours = {k: entry.get(k) for k in METRIC_NAMES}
            ref = PAPER_TABLE1.get(paper_key, {}).get(n) if paper_key else None
            results["table1"][dname][n] = {**ours, "n_shapes": fs.n_shapes, "n_failed": fs.n_failed,
                                           "paper": ref, "paper_dataset": paper_label if ref else None}
            cells = [_fmt(ours[k]) + (f" ({_fmt(ref[k])}, {_diff(ours[k], ref[k])})" if ref else "") for k in METRIC_NAMES]
            shapes = f"{fs.n_shapes} ({fs.n_failed} failed)"
            if paper_key:
                in_paper.append([dname, NAMES.get(n, n), *cells, shapes, paper_label if ref else "not in the paper"])
            else:
                beyond.append([dname, NAMES.get(n, n), *cells, shapes])
    if in_paper:
        rep.p("The paper's McGill values stand beside McGill when `task.mcgill_root` gives it, else beside the "
              "McGill stand-in. " + " ".join(f"**{d}**: {datasets[d].description}." for d in datasets
                                             if d in PAPER_DATASET))
        rep.table(["dataset", "descriptor", *[f"{k} (paper, diff)" for k in METRIC_NAMES], "shapes",
                   "paper's dataset"], in_paper)
    if beyond:
        rep.p("Datasets the paper does not use (no published values): "
              + " ".join(f"**{d}**: {datasets[d].description}." for d in datasets if d not in PAPER_DATASET))
        rep.table(["dataset", "descriptor", *METRIC_NAMES, "shapes"], beyond)
    mcgill_like = "mcgill" if "mcgill" in feats else "shrec07_mcgill"
    for dname, fsets in feats.items():
        ds = datasets[dname]
        panels = {NAMES.get(n, n): (fsets[n].X, fsets[n].labels) for n in names if fsets[n].n_shapes >= 2}
        fig_no = {"tosca": "3", mcgill_like: "4"}.get(dname)
        what = f"Figure {fig_no}" if fig_no else "Beyond the paper"
        rep.figure(plotting.pca_grid(panels, title=f"2-D PCA of each descriptor on {dname}", classes=ds.classes),
                   f"fig{fig_no or ''}_pca_{dname}.png",
                   f"{what}: 2-D PCA projection of each descriptor on {dname} (colour: class).")

    # --- Table 2 and Figure 11 ---------------------------------------------------------------------
    svm_ds = "mcgill" if "mcgill" in feats else (task.svm_dataset if task.svm_dataset in feats else next(iter(feats)))
    rep.h("Table 2: linear-SVM classification")
    fsets = dict(zip(names, align(*(feats[svm_ds][n] for n in names))))  # the same shapes in every row
    ref_name = "lesi" if "lesi" in names else names[0]
    rows, ref_cv, tests = [], None, {}
    same = svm_ds == "mcgill"  # the published values are McGill's: a difference means something only there
    for n in names:
        cv = classify(fsets[n], task)
        tt = compare(fsets[ref_name], fsets[n], task) if n != ref_name else None
        if n == ref_name:
            ref_cv = cv
        if tt is not None:
            tests[n] = tt
        paper = PAPER_TABLE2.get(n)
        results["table2"][n] = {"accuracy_mean": cv["accuracy_mean"], "accuracy_std": cv["accuracy_std"],
                                "paper_mcgill": paper, f"ttest_vs_{ref_name}": tt}
        rows.append([NAMES.get(n, n), f"{100 * cv['accuracy_mean']:.2f}% +- {100 * cv['accuracy_std']:.2f}",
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
          f"two-tailed corrected resampled t-test (Nadeau and Bengio 2003) of {NAMES.get(ref_name)} against each "
          f"descriptor on the same {task.n_repeats} x {task.n_splits} folds, whose overlapping training sets the "
          f"plain paired t-test ignores; *Holm*: adjusted for the {len(tests)} comparisons (Holm 1979)."
          + ("" if same else " The paper's accuracies are McGill's, another dataset than this one: they are "
                             "shown for reference, with no difference column."))
    rep.table(["descriptor", "accuracy (ours)", "accuracy (paper, McGill)" if same else
               "accuracy (paper, on McGill: another dataset)", *(["diff (points)"] if same else []),
               f"p vs {NAMES.get(ref_name)}", "p (Holm)"], rows)
    rep.figure(plotting.confusion(ref_cv["confusion"], ref_cv["classes"],
                                  title=f"{NAMES.get(ref_name)} linear-SVM confusion on {svm_ds}"),
               "fig11_confusion.png", f"Figure 11: confusion matrix of the linear SVM on {NAMES.get(ref_name)} "
                                      f"descriptors ({svm_ds}; rows: true class, fractions of the row).")

    # --- Figure 2 ------------------------------------------------------------------------------------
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
        rows2 = {}
        for n, op_name in (("lesi", "LESI (graph Laplacian)"), ("shapedna", "Shape-DNA (cotangent)")):
            d = build_descriptor(n, normalize=False) if n == "lesi" else build_descriptor(n)
            rows2[op_name] = (describe(mesh, d, cache=cache), describe(small, d, cache=cache))
        a, b = rows2["LESI (graph Laplacian)"]
        c, e = rows2["Shape-DNA (cotangent)"]
        results["figure2"] = {"shape": rec.name, "factor": factor, "lesi_max_rel_change": float(np.max(np.abs(b - a) / a)),
                              "shapedna_mean_ratio": float(np.mean(e / c))}
        rep.figure(plotting.scale_spectra(rows2, factor=factor,
                                          title=f"{rec.name} ({f2.dataset}) and its copy scaled by {factor:g}"),
                   "fig2_scale.png",
                   f"Figure 2: spectra of {rec.name} (blue) and of its copy scaled by {factor:g} (red): raw, "
                   f"logarithm, and log-normalized, for LESI (top) and Shape-DNA (bottom). LESI's spectrum "
                   f"changes by at most {results['figure2']['lesi_max_rel_change']:.1e} (relative), because its "
                   f"heat-kernel width scales with the mesh; Shape-DNA's is multiplied by "
                   f"{results['figure2']['shapedna_mean_ratio']:.3f} (1/{factor:g}^2 = {1 / factor ** 2:.3f}), "
                   f"which the log normalization removes.")
    except (SpecdescError, StopIteration) as exc:
        results["notes"].append(f"figure 2 skipped: {exc}")

    # --- Robustness: Figures 5-10 --------------------------------------------------------------------
    rob_name = task.robustness.dataset
    rep.h(f"Robustness on {rob_name}: Figures 5-10")
    if rob_name in datasets:
        base = datasets[rob_name]
        rob_names = list(task.robustness.descriptors)
        rob_descs = {n: descs.get(n) or build_descriptor(n) for n in rob_names}
        clean = feats[rob_name] if set(rob_names) <= set(names) else None
        table_rows = []
        for pname, fig_pca, fig_dist in (("noise", 5, 8), ("scale", 6, 9), ("downsample", 7, 10)):
            pcfg = task.robustness.perturbations[pname]
            swept = sweep(cfg, base, rob_descs, pcfg, clean=clean)
            clean = swept["clean"]
            pca_panels, dist_panels = {}, {}
            for tag, pf in swept.items():
                if tag == "clean" and pname != "noise":
                    continue  # the clean rows once, before the first perturbation's
                for n in rob_names:
                    fs = pf[n]
                    entry, D = evaluate(fs)
                    results["robustness"].setdefault(n, {})[tag] = {k: entry[k] for k in METRIC_NAMES if k in entry} | (
                        {} if tag == "clean" else {"n_shapes": fs.n_shapes, "n_failed": fs.n_failed})
                    if D is None:
                        continue
                    table_rows.append([NAMES.get(n, n), tag, _fmt(entry["NN"]), _fmt(entry["FT"]), _fmt(entry["ST"]),
                                       f"{fs.n_shapes}" if tag == "clean" else f"{fs.n_shapes} ({fs.n_failed} failed)"])
                    if tag != "clean":
                        pca_panels[f"{NAMES.get(n, n)}, {tag}"] = (fs.X, fs.labels)
                        dist_panels[f"{NAMES.get(n, n)}, {tag}"] = (D, fs.labels)
            what = _describe_perturbation(pname, plain(pcfg.settings))
            rep.figure(plotting.pca_grid(pca_panels, title=f"2-D PCA on {rob_name} under {pname}",
                                         classes=base.classes, ncols=len(rob_names)),
                       f"fig{fig_pca}_pca_{pname}.png",
                       f"Figure {fig_pca}: 2-D PCA of each descriptor (columns) on {rob_name} under {what}.")
            rep.figure(plotting.distance_grid(dist_panels, title=f"Distance matrices on {rob_name} under {pname}",
                                              classes=base.classes, ncols=len(rob_names)),
                       f"fig{fig_dist}_distances_{pname}.png",
                       f"Figure {fig_dist}: Euclidean distance matrices of each descriptor (columns; shapes "
                       f"grouped by class) on {rob_name} under {what}.")
        rep.p("Retrieval under each perturbation (the paper shows these as figures only):")
        rep.table(["descriptor", "perturbation", "NN", "FT", "ST", "shapes"], table_rows)
    else:
        results["notes"].append(f"robustness skipped: dataset {rob_name} not available")

    results["wall_time_s"] = round(time.perf_counter() - t0, 1)
    if results["notes"]:
        rep.h("Notes")
        rep.p("\n".join(f"- {n}" for n in results["notes"]))
    rep.p(f"Computed in {results['wall_time_s']:.0f} s.")
    rep.write()
    write_json(results, outdir / "metrics.json")
    print(f"paper report ({results['wall_time_s']:.0f} s) -> {outdir / 'report.md'}")
    return results

