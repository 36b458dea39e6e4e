"""Classification task: linear-SVM cross-validated accuracy (the paper's Table 2), with an optional
corrected resampled t-test against another descriptor and the confusion matrix (Figure 11)."""

from __future__ import annotations

import time
from pathlib import Path

from omegaconf import DictConfig

from specdesc import plotting
from specdesc.evaluation import check_folds, classify, compare

from ..config import compute, dataset_from_cfg, descriptor_for, descriptor_from_cfg, fold_features, needs_fit, \
    represent, representation_cfg, run_info, svm_kwargs
from ..provenance import provenance
from ..report import title, write_features, write_json


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    rep = representation_cfg(cfg)
    ds = represent(cfg, dataset_from_cfg(cfg), rep)
    label = cfg.descriptor.name
    d = descriptor_from_cfg(cfg.descriptor, kind=ds.kind, cloud_operator=rep.get("surface_operator"))
    descs = {label: d}
    other = cfg.task.get("compare_to")
    if other and other != label:
        descs[other] = descriptor_for(other, rep)
    t = cfg.task
    check_folds([r.label for r in ds], int(t.n_splits), ds.name or "the dataset")  # before any work
    fixed = {k: v for k, v in descs.items() if not needs_fit(v)}
    feats = compute(cfg, fixed, dataset=ds) if fixed else {}
    fitted = {k: v for k, v in descs.items() if needs_fit(v)}
    if fitted:  # a fitted descriptor is fitted inside each training fold, on it alone
        feats.update(fold_features(cfg, fitted, ds))
    fs = feats[label]
    if not needs_fit(d):
        write_features(fs, outdir)
    res = classify(fs, **svm_kwargs(t))
    metrics = {**run_info("classification", label, d, cfg.dataset.name, rep),
               "n_shapes": len(fs.names), "n_failed": len(fs.failures),
               **{k: res[k] for k in ("accuracy_mean", "accuracy_std", "fold_accuracies", "n_splits", "n_repeats",
                                      "confusion", "classes")}}
    if needs_fit(d):
        metrics["vocabulary"] = f"fitted inside each training fold ({len(feats[label].fits)} fits)"
    if other and other != label:
        if not needs_fit(descs[other]):
            write_features(feats[other], outdir, stem=f"features_{other}")
        metrics["ttest"] = compare(fs, feats[other], **svm_kwargs(t))
    if t.figures:
        plotting.save(plotting.confusion(res["confusion"], res["classes"],
                                         title=f"Linear SVM confusion: {title(label, cfg.dataset.name, d.operator)}"),
                      outdir / "confusion.png")
    metrics["wall_time_s"] = round(time.perf_counter() - t0, 2)
    metrics["provenance"] = provenance()
    write_json(metrics, outdir / "metrics.json")
    extra = ""
    if "ttest" in metrics:
        extra = f", corrected resampled t-test vs {other}: p = {metrics['ttest']['p']:.3g}"
    print(f"classification {label} ({d.operator}) on {cfg.dataset.name}: accuracy {100 * res['accuracy_mean']:.2f}% "
          f"+- {100 * res['accuracy_std']:.2f} ({t.n_repeats}x{t.n_splits}-fold, {len(fs.names)} shapes, "
          f"{len(fs.failures)} failed{extra}, {metrics['wall_time_s']:.1f} s) -> {outdir}")
    return metrics
