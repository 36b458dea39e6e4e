"""Robustness task: one descriptor on the clean dataset and on perturbed copies (the paper's
Section 4.4: noise along normals, random scale, 20% downsampling; Figures 5-10)."""

from __future__ import annotations

import time
from pathlib import Path

from omegaconf import DictConfig

from specdesc.compute import FeatureSet
from specdesc.evaluation import check_distance
from specdesc.perturbations import PerturbedDataset

from .common import (
    compute,
    dataset_from_cfg,
    descriptor_from_cfg,
    mesh_cache_from_cfg,
    plain,
    represent,
    representation_cfg,
    run_info,
    write_json,
)
from .retrieval import draw, evaluate, scores


def setting_tag(name: str, params: dict) -> str:
    """A short label for one perturbation setting, e.g. ``noise level=0.01``."""
    if name == "scale":
        return "random scale"
    if name == "downsample":
        return f"downsample {100 * params.get('fraction', 0.2):g}%"
    return f"{name} " + " ".join(f"{k}={v}" for k, v in params.items())


def slug(tag: str) -> str:
    return tag.replace(" ", "_").replace("=", "").replace("%", "pct")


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
    results = {**run_info("robustness", label, d, cfg.dataset.name, representation_cfg(cfg)), "perturbation": cfg.perturbation.name,
               "settings": {}}
    lines = []
    for tag, feats in sweep(cfg, base, {label: d}, cfg.perturbation).items():
        fs = feats[label]
        entry, D = evaluate(fs, cfg.task.distance)
        entry["failures"] = [f.as_row() for f in fs.failures]
        if D is not None and cfg.task.figures:
            draw(fs, D, base.classes, f"{label} on {cfg.dataset.name}, {tag}", outdir, f"_{slug(tag)}")
        results["settings"][tag] = entry
        lines.append(f"  {tag:24s} {scores(entry)} ({fs.n_shapes} shapes, {fs.n_failed} failed)")
    results["wall_time_s"] = round(time.perf_counter() - t0, 2)
    write_json(results, outdir / "metrics.json")
    print(f"robustness {label} ({d.operator}) on {cfg.dataset.name} under {cfg.perturbation.name} "
          f"({results['wall_time_s']:.1f} s) -> {outdir}\n" + "\n".join(lines))
    return results
