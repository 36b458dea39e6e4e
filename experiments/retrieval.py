"""Retrieval task: the PSB metrics of one descriptor on one dataset (the paper's Table 1)."""

from __future__ import annotations

import time
from pathlib import Path

from omegaconf import DictConfig

from specdesc import plotting
from specdesc.evaluation import METRIC_NAMES, pairwise_distances, retrieval_metrics

from .common import compute, dataset_from_cfg, descriptor_from_cfg, title, write_features, write_json


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    ds = dataset_from_cfg(cfg)
    label = cfg.descriptor.name
    fs = compute(cfg, {label: descriptor_from_cfg(cfg.descriptor)}, dataset=ds)[label]
    write_features(fs, outdir)
    metrics = {"task": "retrieval", "descriptor": label, "dataset": cfg.dataset.name,
               "distance": cfg.task.distance, "n_shapes": fs.n_shapes, "n_failed": fs.n_failed}
    if fs.n_shapes >= 2:
        D = pairwise_distances(fs.X, cfg.task.distance)
        m = retrieval_metrics(D, fs.labels)
        metrics.update({k: m[k] for k in METRIC_NAMES})
        if cfg.task.figures:
            t = title(label, cfg.dataset.name)
            plotting.save(plotting.pca_scatter(fs.X, fs.labels, title=f"2-D PCA: {t}", classes=ds.classes),
                          outdir / "pca.png")
            plotting.save(plotting.distance_matrix(D, fs.labels, title=f"Distances: {t}", classes=ds.classes),
                          outdir / "distances.png")
    metrics["wall_time_s"] = round(time.perf_counter() - t0, 2)
    write_json(metrics, outdir / "metrics.json")
    scores = " ".join(f"{k} {metrics[k]:.4f}" for k in METRIC_NAMES if k in metrics)
    print(f"retrieval {label} on {cfg.dataset.name}: {scores} ({fs.n_shapes} shapes, {fs.n_failed} failed, "
          f"{metrics['wall_time_s']:.1f} s) -> {outdir}")
    return metrics
