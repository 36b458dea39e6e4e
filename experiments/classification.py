"""Classification task: linear-SVM cross-validated accuracy (the paper's Table 2), with an optional
paired t-test against another descriptor and the confusion matrix (Figure 11)."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from omegaconf import DictConfig

from specdesc import build_descriptor, plotting
from specdesc.evaluation import cross_validate, paired_ttest

from .common import compute, dataset_from_cfg, descriptor_from_cfg, title, write_features, write_json


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    ds = dataset_from_cfg(cfg)
    label = cfg.descriptor.name
    descs = {label: descriptor_from_cfg(cfg.descriptor)}
    other = cfg.task.get("compare_to")
    if other and other != label:
        descs[other] = build_descriptor(other)
    feats = compute(cfg, descs, dataset=ds)
    fs = feats[label]
    write_features(fs, outdir)
    t = cfg.task
    res = cross_validate(fs.X, fs.labels, n_splits=int(t.n_splits), n_repeats=int(t.n_repeats), seed=int(t.seed),
                         scale=bool(t.scale), C=float(t.C))
    metrics = {"task": "classification", "descriptor": label, "dataset": cfg.dataset.name,
               "n_shapes": fs.n_shapes, "n_failed": fs.n_failed,
               "accuracy_mean": res["accuracy_mean"], "accuracy_std": res["accuracy_std"],
               "fold_accuracies": res["fold_accuracies"], "n_splits": res["n_splits"], "n_repeats": res["n_repeats"],
               "confusion": res["confusion"], "classes": res["classes"]}
    if other and other != label:
        fo = feats[other]
        write_features(fo, outdir, stem=f"features_{other}")
        pos_b = {n: j for j, n in enumerate(fo.names)}
        ia = np.array([i for i, n in enumerate(fs.names) if n in pos_b], dtype=np.int64)  # dataset order
        ib = np.array([pos_b[fs.names[i]] for i in ia], dtype=np.int64)
        common = fs.names[ia]
        tt = paired_ttest(fs.X[ia], fo.X[ib], fs.labels[ia], n_splits=int(t.n_splits), seed=int(t.seed),
                          scale=bool(t.scale), C=float(t.C))
        metrics["ttest"] = {"against": other, "n_shapes": int(len(common)), **tt}
    if t.figures:
        plotting.save(plotting.confusion(res["confusion"], res["classes"],
                                         title=f"Linear SVM confusion: {title(label, cfg.dataset.name)}"),
                      outdir / "confusion.png")
    metrics["wall_time_s"] = round(time.perf_counter() - t0, 2)
    write_json(metrics, outdir / "metrics.json")
    extra = ""
    if "ttest" in metrics:
        extra = f", paired t-test vs {other}: p = {metrics['ttest']['p']:.3g}"
    print(f"classification {label} on {cfg.dataset.name}: accuracy {100 * res['accuracy_mean']:.2f}% "
          f"+- {100 * res['accuracy_std']:.2f} ({t.n_repeats}x{t.n_splits}-fold, {fs.n_shapes} shapes, "
          f"{fs.n_failed} failed{extra}, {metrics['wall_time_s']:.1f} s) -> {outdir}")
    return metrics
