"""Retrieval task: the PSB metrics of one descriptor on one dataset (the paper's Table 1), and, with
``task.query_representation``, of one representation's shapes queried against another's."""

from __future__ import annotations

import time
from pathlib import Path

from omegaconf import DictConfig

from specdesc import SpecdescError
from specdesc.evaluation import check_distance, retrieve, retrieve_across

from ..config import (compute, dataset_from_cfg, descriptor_from_cfg, fit_on, needs_fit, query_representation,
                      represent, representation_cfg, representation_info, run_info, vocabulary_of)
from ..provenance import provenance
from ..report import draw_retrieval, scores, title, write_features, write_json


def run(cfg: DictConfig, outdir: Path) -> dict:
    t0 = time.perf_counter()
    check_distance(cfg.task.distance)  # before any work
    base = dataset_from_cfg(cfg)
    rep = representation_cfg(cfg)
    ds = represent(cfg, base, rep)
    label = cfg.descriptor.name
    d = descriptor_from_cfg(cfg.descriptor, kind=ds.kind, cloud_operator=rep.get("surface_operator"))
    check_distance(cfg.task.distance, eigenvalues=d.values_are_eigenvalues(), what=label)
    vocab = vocabulary_of(cfg, ds, cfg.dataset.name) if needs_fit(d) else None
    if vocab is not None:  # fitted on the vocabulary set, its state saved beside the features
        d = fit_on(cfg, {label: d}, vocab)[label]
        d.save_state(outdir / "vocabulary.npz")
    fs = compute(cfg, {label: d}, dataset=ds, vocabulary=vocab)[label]
    write_features(fs, outdir)
    metrics = {**run_info("retrieval", label, d, cfg.dataset.name, rep), "distance": cfg.task.distance}
    if vocab is not None:
        metrics["vocabulary"] = vocab.label
    qrep = query_representation(cfg)
    if qrep is None:
        entry, D = retrieve(fs, cfg.task.distance)
        if D is not None and cfg.task.figures:
            draw_retrieval(fs, D, ds.classes, title(label, cfg.dataset.name, d.operator), outdir)
        what = f"retrieval {label} ({d.operator}) on {cfg.dataset.name}" + \
            (f", vocabulary from {vocab.label}" if vocab is not None else "")
        count = f"{fs.n_shapes} shapes, {fs.n_failed} failed"
    else:  # queries in one representation, the database in the run's
        qds = represent(cfg, base, qrep)
        dq = descriptor_from_cfg(cfg.descriptor, kind=qds.kind, cloud_operator=qrep.get("surface_operator"))
        if vocab is not None:  # two representations would need two vocabularies, and one fit honest for both
            raise SpecdescError(f"{label} is fitted on training shapes; retrieval across representations "
                                "(task.query_representation) takes fixed descriptors only")
        fq = compute(cfg, {label: dq}, dataset=qds, vocabulary=vocab)[label]
        write_features(fq, outdir, stem="features_query")
        entry, _ = retrieve_across(fq, fs, cfg.task.distance)
        metrics["query"] = {**representation_info(qrep), "operator": dq.operator,
                            "operator_params": dq.request().operator_params}
        what = (f"cross retrieval {label}: {qrep.name} queries ({dq.operator}) against the {rep.name} database "
                f"({d.operator}) of {cfg.dataset.name}")
        count = f"{fq.n_shapes} queries, {fs.n_shapes} in the database, {entry['n_failed']} failed"
    metrics.update(entry)
    metrics["wall_time_s"] = round(time.perf_counter() - t0, 2)
    metrics["provenance"] = provenance()
    write_json(metrics, outdir / "metrics.json")
    print(f"{what}: {scores(metrics)} ({count}, {metrics['wall_time_s']:.1f} s) -> {outdir}")
    return metrics
