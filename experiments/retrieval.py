"""Retrieval task: the PSB metrics of one descriptor on one dataset (the paper's Table 1), and, with
``task.query_representation``, of one representation's shapes queried against another's."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from omegaconf import DictConfig, OmegaConf

from specdesc import plotting
from specdesc.features import FeatureSet
from specdesc.evaluation import METRIC_NAMES, check_distance, evaluate_cross_retrieval, evaluate_retrieval

from .common import (
    compute,
    dataset_from_cfg,
    descriptor_from_cfg,
    plain,
    represent,
    representation_cfg,
    representation_info,
    run_info,
    title,
    write_features,
    write_json,
)


def evaluate(fs: FeatureSet, distance: str = "euclidean") -> tuple[dict, np.ndarray | None]:
    """How many shapes were described and, with two or more, their PSB metrics; and the distances."""
    entry = {"n_shapes": fs.n_shapes, "n_failed": fs.n_failed}
    if fs.n_shapes < 2:
        return entry, None
    m, D = evaluate_retrieval(fs.X, fs.labels, distance)
    entry.update({k: m[k] for k in (*METRIC_NAMES, "mAP", "pr", "per_class", "ci", "n_classes", "warnings") if k in m})
    return entry, D


def evaluate_cross(queries: FeatureSet, database: FeatureSet, distance: str = "euclidean") -> tuple[dict, np.ndarray]:
    """PSB metrics of ``queries`` ranked against ``database`` (class-level relevance, every database
    shape ranked, the query's own among them) and the self-match rate: how often the nearest database
    shape is the query's own (matched by name)."""
    row = {n: j for j, n in enumerate(database.names)}
    own = np.array([row.get(n, -1) for n in queries.names], dtype=np.int64)
    m, D = evaluate_cross_retrieval(queries.X, queries.labels, database.X, database.labels, distance, own=own)
    entry = {"n_queries": queries.n_shapes, "n_database": database.n_shapes,
             "n_failed": queries.n_failed + database.n_failed,
             **{k: m[k] for k in (*METRIC_NAMES, "mAP", "self_match", "pr", "per_class", "ci") if k in m}}
    return entry, D


def draw(fs: FeatureSet, D: np.ndarray, classes, name: str, outdir: Path, suffix: str = "") -> None:
    """The 2-D PCA scatter and the class-ordered distance matrix of one feature set."""
    plotting.save(plotting.pca_scatter(fs.X, fs.labels, title=f"2-D PCA: {name}", classes=classes),
                  outdir / f"pca{suffix}.png")
    plotting.save(plotting.distance_matrix(D, fs.labels, title=f"Distances: {name}", classes=classes),
                  outdir / f"distances{suffix}.png")


def scores(entry: dict) -> str:
    return " ".join(f"{k} {entry[k]:.4f}" for k in (*METRIC_NAMES, "mAP", "self_match") if k in entry)


def query_representation(cfg: DictConfig) -> DictConfig | None:
    """``task.query_representation`` (a ``conf/representation`` name) with ``task.query`` over it."""
    name = cfg.task.get("query_representation")
    if not name:
        return None
    rep = representation_cfg(cfg, name)
    over = {k: v for k, v in (plain(cfg.task.get("query")) or {}).items() if v is not None}
    return OmegaConf.merge(rep, over)


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    check_distance(cfg.task.distance)  # before any work
    base = dataset_from_cfg(cfg)
    rep = representation_cfg(cfg)
    ds = represent(cfg, base, rep)
    label = cfg.descriptor.name
    d = descriptor_from_cfg(cfg.descriptor)
    check_distance(cfg.task.distance, eigenvalues=d.values_are_eigenvalues(), what=label)
    fs = compute(cfg, {label: d}, dataset=ds)[label]
    write_features(fs, outdir)
    metrics = {**run_info("retrieval", label, d, cfg.dataset.name, rep), "distance": cfg.task.distance}
    qrep = query_representation(cfg)
    if qrep is None:
        entry, D = evaluate(fs, cfg.task.distance)
        if D is not None and cfg.task.figures:
            draw(fs, D, ds.classes, title(label, cfg.dataset.name, d.operator), outdir)
        what = f"retrieval {label} ({d.operator}) on {cfg.dataset.name}"
        count = f"{fs.n_shapes} shapes, {fs.n_failed} failed"
    else:  # queries in one representation, the database in the run's
        dq = descriptor_from_cfg(cfg.descriptor, operator=qrep.surface_operator)
        fq = compute(cfg, {label: dq}, dataset=represent(cfg, base, qrep))[label]
        write_features(fq, outdir, stem="features_query")
        entry, _ = evaluate_cross(fq, fs, cfg.task.distance)
        rq = dq.request()
        metrics["query"] = {**representation_info(qrep), "operator": dq.operator,
                            "operator_params": rq.operator_params if rq is not None else dq.operator_params}
        what = (f"cross retrieval {label}: {qrep.name} queries ({dq.operator}) against the {rep.name} database "
                f"({d.operator}) of {cfg.dataset.name}")
        count = f"{fq.n_shapes} queries, {fs.n_shapes} in the database, {entry['n_failed']} failed"
    metrics.update(entry)
    metrics["wall_time_s"] = round(time.perf_counter() - t0, 2)
    write_json(metrics, outdir / "metrics.json")
    print(f"{what}: {scores(metrics)} ({count}, {metrics['wall_time_s']:.1f} s) -> {outdir}")
    return metrics
