"""Classification task: linear-SVM cross-validated accuracy (the paper's Table 2), with an optional
paired t-test against another descriptor and the confusion matrix (Figure 11)."""

from __future__ import annotations

import time
from collections import Counter
from pathlib import Path

from omegaconf import DictConfig

from specdesc import SpecdescError, plotting
from specdesc.features import FeatureSet, align
from specdesc.evaluation import cross_validate, paired_ttest

from .common import (
    compute,
    dataset_from_cfg,
    descriptor_for,
    descriptor_from_cfg,
    represent,
    representation_cfg,
    run_info,
    title,
    write_features,
    write_json,
)


def _svm(t) -> dict:
    return {"seed": int(t.seed), "scale": bool(t.scale), "C": float(t.get("C", 1.0))}


def check_folds(ds, t) -> None:
    """Refuse, before anything is computed, a fold count that the dataset's classes cannot fill."""
    sizes = Counter(r.label for r in ds)
    k = int(t.n_splits)
    if len(sizes) < 2 or max(sizes.values()) < k:
        biggest = max(sizes.values()) if sizes else 0
        raise SpecdescError(
            f"{k}-fold cross-validation needs two classes and one with at least {k} shapes; the largest class "
            f"of {ds.name or 'the dataset'} has {biggest} ({len(sizes)} classes): set "
            f"task.n_splits={max(2, biggest)} or use more shapes per class")


def classify(fs: FeatureSet, t) -> dict:
    """Repeated stratified k-fold accuracy of a linear SVM on one feature set (``t``: the task config)."""
    return cross_validate(fs.X, fs.labels, n_splits=int(t.n_splits), n_repeats=int(t.n_repeats), **_svm(t))


def compare(a: FeatureSet, b: FeatureSet, t) -> dict:
    """Corrected resampled t-test of ``a`` against ``b`` on one set of repeated folds over the shapes
    both hold."""
    a, b = align(a, b)
    tt = paired_ttest(a.X, b.X, a.labels, n_splits=int(t.n_splits), n_repeats=int(t.n_repeats), **_svm(t))
    return {"against": b.descriptor, "n_shapes": a.n_shapes, **tt}


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    rep = representation_cfg(cfg)
    ds = represent(cfg, dataset_from_cfg(cfg), rep)
    label = cfg.descriptor.name
    d = descriptor_from_cfg(cfg.descriptor)
    descs = {label: d}
    other = cfg.task.get("compare_to")
    if other and other != label:
        descs[other] = descriptor_for(other, rep)
    check_folds(ds, cfg.task)  # before any work
    feats = compute(cfg, descs, dataset=ds)
    fs = feats[label]
    write_features(fs, outdir)
    t = cfg.task
    res = classify(fs, t)
    metrics = {**run_info("classification", label, d, cfg.dataset.name, rep),
               "n_shapes": fs.n_shapes, "n_failed": fs.n_failed,
               **{k: res[k] for k in ("accuracy_mean", "accuracy_std", "fold_accuracies", "n_splits", "n_repeats",
                                      "confusion", "classes")}}
    if other and other != label:
        write_features(feats[other], outdir, stem=f"features_{other}")
        metrics["ttest"] = compare(fs, feats[other], t)
    if t.figures:
        plotting.save(plotting.confusion(res["confusion"], res["classes"],
                                         title=f"Linear SVM confusion: {title(label, cfg.dataset.name, d.operator)}"),
                      outdir / "confusion.png")
    metrics["wall_time_s"] = round(time.perf_counter() - t0, 2)
    write_json(metrics, outdir / "metrics.json")
    extra = ""
    if "ttest" in metrics:
        extra = f", paired t-test vs {other}: p = {metrics['ttest']['p']:.3g}"
    print(f"classification {label} ({d.operator}) on {cfg.dataset.name}: accuracy {100 * res['accuracy_mean']:.2f}% "
          f"+- {100 * res['accuracy_std']:.2f} ({t.n_repeats}x{t.n_splits}-fold, {fs.n_shapes} shapes, "
          f"{fs.n_failed} failed{extra}, {metrics['wall_time_s']:.1f} s) -> {outdir}")
    return metrics
