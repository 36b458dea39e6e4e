"""Retrieval task: the PSB metrics of one descriptor on one dataset (the paper's Table 1)."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from omegaconf import DictConfig

from specdesc import plotting
from specdesc.compute import FeatureSet
from specdesc.evaluation import METRIC_NAMES, evaluate_retrieval

from .common import compute, dataset_from_cfg, descriptor_from_cfg, run_info, title, write_features, write_json


def evaluate(fs: FeatureSet, distance: str = "euclidean") -> tuple[dict, np.ndarray | None]:
    """How many shapes were described and, with two or more, their PSB metrics; and the distances."""
    entry = {"n_shapes": fs.n_shapes, "n_failed": fs.n_failed}
    if fs.n_shapes < 2:
        return entry, None
    m, D = evaluate_retrieval(fs.X, fs.labels, distance)
    entry.update({k: m[k] for k in METRIC_NAMES})
    return entry, D


def draw(fs: FeatureSet, D: np.ndarray, classes, name: str, outdir: Path, suffix: str = "") -> None:
    """The 2-D PCA scatter and the class-ordered distance matrix of one feature set."""
    plotting.save(plotting.pca_scatter(fs.X, fs.labels, title=f"2-D PCA: {name}", classes=classes),
                  outdir / f"pca{suffix}.png")
    plotting.save(plotting.distance_matrix(D, fs.labels, title=f"Distances: {name}", classes=classes),
                  outdir / f"distances{suffix}.png")


def scores(entry: dict) -> str:
    return " ".join(f"{k} {entry[k]:.4f}" for k in METRIC_NAMES if k in entry)


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    ds = dataset_from_cfg(cfg)
    label = cfg.descriptor.name
    d = descriptor_from_cfg(cfg.descriptor)
    fs = compute(cfg, {label: d}, dataset=ds)[label]
    write_features(fs, outdir)
    entry, D = evaluate(fs, cfg.task.distance)
    metrics = {**run_info("retrieval", label, d, cfg.dataset.name), "distance": cfg.task.distance, **entry}
    if D is not None and cfg.task.figures:
        draw(fs, D, ds.classes, title(label, cfg.dataset.name, d.operator), outdir)
    metrics["wall_time_s"] = round(time.perf_counter() - t0, 2)
    write_json(metrics, outdir / "metrics.json")
    print(f"retrieval {label} ({d.operator}) on {cfg.dataset.name}: {scores(metrics)} ({fs.n_shapes} shapes, "
          f"{fs.n_failed} failed, {metrics['wall_time_s']:.1f} s) -> {outdir}")
    return metrics
