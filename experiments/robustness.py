"""Robustness task: one descriptor on the clean dataset and on perturbed copies (the paper's
Section 4.4: noise along normals, random scale, 20% downsampling; Figures 5-10), and the SHREC'10
protocol: the transformed shapes queried against the database of clean ones.

    python run.py task=robustness descriptor=lesi perturbation=holes   # holes at strengths 1-5

For every setting ``metrics.json`` holds the retrieval within the perturbed set (as the paper
measures it) and, under ``against_clean``, the SHREC'10 scores: NN, FT, mAP of each transformed
shape ranked against every clean shape (class-level relevance, its own clean shape among them), how
often its own clean shape comes first, and the normalized displacement ``|d(x') - d(x)|`` divided by
the median distance between two clean shapes of one class (0: the descriptor did not move; 1: it
moved as far as a typical classmate is).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from omegaconf import DictConfig

from specdesc.features import FeatureSet
from specdesc.evaluation import check_distance, pairwise_distances
from specdesc.datasets import PerturbedDataset

from .common import (
    compute,
    dataset_from_cfg,
    descriptor_from_cfg,
    mesh_cache_from_cfg,
    plain,
    represent,
    representation_cfg,
    run_info,
    write_features,
    write_json,
)
from .retrieval import draw, evaluate, evaluate_cross, scores


def setting_tag(name: str, params: dict) -> str:
    """A short label for one perturbation setting, e.g. ``noise level=0.01``, ``holes 3``."""
    if set(params) == {"strength"}:
        return f"{name} {params['strength']}"
    if name == "scale":
        return "random scale"
    if name == "downsample":
        return f"downsample {100 * params.get('fraction', 0.2):g}%"
    return f"{name} " + " ".join(f"{k}={v}" for k, v in params.items())


def slug(tag: str) -> str:
    return tag.replace(" ", "_").replace("=", "").replace("%", "pct")


def within_class_scale(clean: FeatureSet, distance: str = "euclidean") -> float:
    """The median distance between two clean shapes of one class (what displacements are divided by)."""
    D = pairwise_distances(clean.X, distance)
    lab = np.asarray(clean.labels)
    same = np.triu(lab[:, None] == lab[None, :], k=1)
    return float(np.median(D[same])) if same.any() else float("nan")


def displacement(clean: FeatureSet, moved: FeatureSet, distance: str = "euclidean",
                 scale: float | None = None) -> np.ndarray:
    """Per shape described in both, ``d(x', x)`` over the clean set's median within-class distance."""
    row = {n: i for i, n in enumerate(clean.names)}
    pairs = [(row[n], j) for j, n in enumerate(moved.names) if n in row]
    if not pairs:
        return np.zeros(0)
    i, j = np.asarray(pairs).T
    d = np.array([pairwise_distances(moved.X[b:b + 1], distance, Y=clean.X[a:a + 1])[0, 0] for a, b in zip(i, j)])
    return d / (within_class_scale(clean, distance) if scale is None else scale)


def against_clean(clean: FeatureSet, moved: FeatureSet, distance: str = "euclidean",
                  scale: float | None = None) -> dict:
    """The SHREC'10 scores of one transformed set: its shapes queried against the clean database
    (NN, FT, ST, E, DCG, mAP, own first) and their normalized displacement (mean, median, max);
    NaN scores when no transformed shape was described."""
    out = {"n_queries": moved.n_shapes, "n_failed": moved.n_failed}
    if moved.n_shapes == 0 or clean.n_shapes == 0:
        return {**out, **{k: float("nan") for k in ("NN", "FT", "mAP", "self_match", "displacement")}}
    entry, _ = evaluate_cross(moved, clean, distance)
    disp = displacement(clean, moved, distance, scale)
    return {**out, **{k: entry[k] for k in ("NN", "FT", "ST", "E", "DCG", "mAP", "self_match", "per_class")},
            "displacement": float(disp.mean()), "displacement_median": float(np.median(disp)),
            "displacement_max": float(disp.max())}


def perturbed_datasets(cfg: DictConfig, ds, pcfg) -> list[tuple[str, object]]:
    """(tag, dataset) for every setting of the perturbation config ``pcfg`` (a ``conf/perturbation`` node),
    in the run's representation: the meshes are perturbed first, then (``representation=pointcloud``)
    sampled."""
    return [(setting_tag(pcfg.name, setting),
             represent(cfg, PerturbedDataset(ds, pcfg.name, setting, seed=int(pcfg.seed),
                                             cache=mesh_cache_from_cfg(cfg))))
            for setting in plain(pcfg.settings) or [{}]]


def sweep(cfg: DictConfig, base, descriptors: dict, pcfg,
          clean: dict | None = None) -> dict[str, dict[str, FeatureSet]]:
    """``{tag: {label: FeatureSet}}`` for the clean dataset (or the given ``clean`` features) and
    every setting of ``pcfg``, all in the run's representation."""
    out = {"clean": clean if clean is not None else compute(cfg, descriptors, dataset=represent(cfg, base))}
    for tag, ds in perturbed_datasets(cfg, base, pcfg):
        out[tag] = compute(cfg, descriptors, dataset=ds)
    return out


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    check_distance(cfg.task.distance)  # before any work
    base = dataset_from_cfg(cfg)
    label = cfg.descriptor.name
    d = descriptor_from_cfg(cfg.descriptor)
    check_distance(cfg.task.distance, eigenvalues=d.values_are_eigenvalues(), what=label)
    results = {**run_info("robustness", label, d, cfg.dataset.name, representation_cfg(cfg)), "perturbation": cfg.perturbation.name,
               "settings": {}}
    lines = []
    swept = sweep(cfg, base, {label: d}, cfg.perturbation)
    clean = swept["clean"][label]
    scale = within_class_scale(clean, cfg.task.distance) if clean.n_shapes >= 2 else None
    for tag, feats in swept.items():
        fs = feats[label]
        write_features(fs, outdir, "features" if tag == "clean" else f"features_{slug(tag)}")
        entry, D = evaluate(fs, cfg.task.distance)
        entry["failures"] = [f.as_row() for f in fs.failures]
        if tag != "clean" and scale is not None:
            entry["against_clean"] = against_clean(clean, fs, cfg.task.distance, scale)
        if D is not None and cfg.task.figures:
            draw(fs, D, base.classes, f"{label} on {cfg.dataset.name}, {tag}", outdir, f"_{slug(tag)}")
        results["settings"][tag] = entry
        vs = entry.get("against_clean")
        vs = "" if vs is None else (f" | against clean: NN {vs['NN']:.4f} FT {vs['FT']:.4f} mAP {vs['mAP']:.4f} "
                                    f"displacement {vs['displacement']:.3f}")
        lines.append(f"  {tag:24s} {scores(entry)}{vs} ({fs.n_shapes} shapes, {fs.n_failed} failed)")
    results["wall_time_s"] = round(time.perf_counter() - t0, 2)
    write_json(results, outdir / "metrics.json")
    print(f"robustness {label} ({d.operator}) on {cfg.dataset.name} under {cfg.perturbation.name} "
          f"({results['wall_time_s']:.1f} s) -> {outdir}\n" + "\n".join(lines))
    return results
