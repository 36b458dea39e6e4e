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

from omegaconf import DictConfig

from specdesc.evaluation import against_clean, check_distance, retrieve, within_class_scale

from ..config import dataset_from_cfg, descriptor_from_cfg, represent, representation_cfg, run_info, sweep
from ..provenance import provenance
from ..report import draw_retrieval, scores, slug, write_features, write_json


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    check_distance(cfg.task.distance)  # before any work
    base = dataset_from_cfg(cfg)
    label = cfg.descriptor.name
    rep = representation_cfg(cfg)
    d = descriptor_from_cfg(cfg.descriptor, kind=represent(cfg, base, rep).kind, cloud_operator=rep.get("surface_operator"))
    check_distance(cfg.task.distance, eigenvalues=d.values_are_eigenvalues(), what=label)
    results = {**run_info("robustness", label, d, cfg.dataset.name, rep), "perturbation": cfg.perturbation.name,
               "settings": {}}
    lines = []
    swept = sweep(cfg, base, {label: d}, cfg.perturbation)
    clean = swept["clean"][label]
    scale = within_class_scale(clean, cfg.task.distance) if clean.n_shapes >= 2 else None
    for tag, feats in swept.items():
        fs = feats[label]
        write_features(fs, outdir, "features" if tag == "clean" else f"features_{slug(tag)}")
        entry, D = retrieve(fs, cfg.task.distance)
        entry["failures"] = [f.as_row() for f in fs.failures]
        if tag != "clean" and scale is not None:
            entry["against_clean"] = against_clean(clean, fs, cfg.task.distance, scale)
        if D is not None and cfg.task.figures:
            draw_retrieval(fs, D, base.classes, f"{label} on {cfg.dataset.name}, {tag}", outdir, f"_{slug(tag)}")
        results["settings"][tag] = entry
        vs = entry.get("against_clean")
        vs = "" if vs is None else (f" | against clean: NN {vs['NN']:.4f} FT {vs['FT']:.4f} mAP {vs['mAP']:.4f} "
                                    f"displacement {vs['displacement']:.3f}")
        lines.append(f"  {tag:24s} {scores(entry)}{vs} ({fs.n_shapes} shapes, {fs.n_failed} failed)")
    results["wall_time_s"] = round(time.perf_counter() - t0, 2)
    results["provenance"] = provenance()
    write_json(results, outdir / "metrics.json")
    print(f"robustness {label} ({d.operator}) on {cfg.dataset.name} under {cfg.perturbation.name} "
          f"({results['wall_time_s']:.1f} s) -> {outdir}\n" + "\n".join(lines))
    return results
