"""Robustness task: one descriptor on the clean dataset and on perturbed copies (the paper's
Section 4.4: noise along normals, random scale, 20% downsampling; Figures 5-10)."""

from __future__ import annotations

import time
from pathlib import Path

from omegaconf import DictConfig

from specdesc import plotting
from specdesc.evaluation import METRIC_NAMES, pairwise_distances, retrieval_metrics
from specdesc.perturbations import PerturbedDataset

from .common import compute, mesh_cache_from_cfg, dataset_from_cfg, descriptor_from_cfg, plain, write_json


def setting_tag(name: str, params: dict) -> str:
    """A short label for one perturbation setting, e.g. ``noise level=0.01``."""
    if name == "scale":
        return "random scale"
    if name == "downsample":
        return f"downsample {100 * params.get('fraction', 0.2):g}%"
    return f"{name} " + " ".join(f"{k}={v}" for k, v in params.items())


def perturbed_datasets(cfg: DictConfig, ds):
    """(tag, dataset) for the clean dataset and every configured perturbation setting."""
    out = [("clean", ds)]
    p = cfg.perturbation
    for setting in plain(p.settings) or [{}]:
        out.append((setting_tag(p.name, setting),
                    PerturbedDataset(ds, p.name, setting, seed=int(p.seed), cache=mesh_cache_from_cfg(cfg))))
    return out


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    base = dataset_from_cfg(cfg)
    label = cfg.descriptor.name
    desc = descriptor_from_cfg(cfg.descriptor)
    results = {"task": "robustness", "descriptor": label, "dataset": cfg.dataset.name,
               "perturbation": cfg.perturbation.name, "settings": {}}
    lines = []
    for tag, ds in perturbed_datasets(cfg, base):
        fs = compute(cfg, {label: desc}, dataset=ds)[label]
        slug = tag.replace(" ", "_").replace("=", "").replace("%", "pct")
        entry = {"n_shapes": fs.n_shapes, "n_failed": fs.n_failed,
                 "failures": [f.as_row() for f in fs.failures]}
        if fs.n_shapes >= 2:
            D = pairwise_distances(fs.X, cfg.task.distance)
            m = retrieval_metrics(D, fs.labels)
            entry.update({k: m[k] for k in METRIC_NAMES})
            if cfg.task.figures:
                t = f"{label} on {cfg.dataset.name}, {tag}"
                plotting.save(plotting.pca_scatter(fs.X, fs.labels, title=f"2-D PCA: {t}", classes=base.classes),
                              outdir / f"pca_{slug}.png")
                plotting.save(plotting.distance_matrix(D, fs.labels, title=f"Distances: {t}", classes=base.classes),
                              outdir / f"distances_{slug}.png")
        results["settings"][tag] = entry
        lines.append(f"  {tag:24s} " + " ".join(f"{k} {entry[k]:.4f}" for k in METRIC_NAMES if k in entry)
                     + f" ({fs.n_shapes} shapes, {fs.n_failed} failed)")
    results["wall_time_s"] = round(time.perf_counter() - t0, 2)
    write_json(results, outdir / "metrics.json")
    print(f"robustness {label} on {cfg.dataset.name} under {cfg.perturbation.name} "
          f"({results['wall_time_s']:.1f} s) -> {outdir}\n" + "\n".join(lines))
    return results
