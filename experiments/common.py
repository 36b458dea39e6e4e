"""Shared steps of the tasks: build datasets and descriptors from a config, compute, write outputs."""

from __future__ import annotations

import csv
import json
import logging
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from specdesc import Descriptor, SpecdescError, build_descriptor
from specdesc.compute import FeatureSet, compute_features
from specdesc.datasets import build_dataset
from specdesc.spectrum import SpectrumCache

log = logging.getLogger(__name__)


def plain(node) -> Any:
    return OmegaConf.to_container(node, resolve=True) if isinstance(node, DictConfig) else node


def dataset_from_cfg(cfg: DictConfig, node=None):
    """The dataset of a ``conf/dataset/*.yaml`` node (default: the run's ``dataset``)."""
    node = cfg.dataset if node is None else node
    return build_dataset(node.name, **(plain(node.get("params", {})) or {}))


def descriptor_from_cfg(dcfg) -> Descriptor:
    """The descriptor of a ``conf/descriptor/*.yaml`` node: ``name``, ``params``, ``operator``, ``operator_params``."""
    params = dict(plain(dcfg.get("params", {})) or {})
    if dcfg.get("operator") is not None:
        params["operator"] = dcfg.operator
    given = {k: v for k, v in (plain(dcfg.get("operator_params")) or {}).items() if v is not None}
    if given:  # the yaml lists every operator's parameters as null: keep the ones set
        params["operator_params"] = given
    return build_descriptor(dcfg.name, **params)


def run_info(task: str, label: str, d: Descriptor, dataset: str) -> dict:
    """The fields every task's ``metrics.json`` starts with (``experiments.collect`` tables them)."""
    return {"task": task, "descriptor": label, "operator": d.operator,
            "operator_params": d.request().operator_params, "dataset": dataset}


def cache_dir_from_cfg(cfg: DictConfig, sub: str):
    """False when caching is off, ``paths.cache/<sub>`` when a cache root is configured, else True
    (the library's default location)."""
    if not cfg.compute.cache:
        return False
    root = cfg.paths.get("cache")
    return Path(root) / sub if root else True


def cache_from_cfg(cfg: DictConfig):
    """The spectrum cache of a config."""
    where = cache_dir_from_cfg(cfg, "spectra")
    return SpectrumCache(where) if isinstance(where, Path) else where


def mesh_cache_from_cfg(cfg: DictConfig):
    """Where perturbed meshes are cached."""
    return cache_dir_from_cfg(cfg, "meshes")


def compute(cfg: DictConfig, descriptors: dict[str, Any], dataset=None) -> dict[str, FeatureSet]:
    """FeatureSets of ``descriptors`` (label -> Descriptor) on the configured dataset."""
    ds = dataset if dataset is not None else dataset_from_cfg(cfg)
    c = cfg.compute
    feats = compute_features(
        ds, descriptors, n_jobs=int(c.n_jobs), cache=cache_from_cfg(cfg), check=bool(c.check),
        progress=c.progress, prefetch=list(c.get("prefetch") or []) or None, backend=c.backend,
        address=c.get("address"),
    )
    for label, fs in feats.items():
        if len(ds) and fs.n_shapes == 0:  # nothing to evaluate: the run fails, saying why
            reasons = "; ".join(sorted({f"{f.stage}: {f.error}" for f in fs.failures})[:3])
            raise SpecdescError(f"every one of the {len(ds)} shapes of {ds.name or 'the dataset'} failed for "
                                f"{label} (first reasons: {reasons})")
    return feats


def write_features(fs: FeatureSet, outdir: Path, stem: str = "features") -> None:
    fs.save(outdir / f"{stem}.npz")
    if fs.failures:
        path = outdir / ("failures.csv" if stem == "features" else f"failures_{stem}.csv")
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=["name", "descriptor", "stage", "error"])
            w.writeheader()
            for f in fs.failures:
                w.writerow(f.as_row())


def write_json(obj: dict, path: Path) -> None:
    path.write_text(json.dumps(obj, indent=2, default=_json_default) + "\n")


def _json_default(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return repr(x)


def title(descriptor: str, dataset: str, extra: str = "") -> str:
    return f"{descriptor} on {dataset}" + (f" ({extra})" if extra else "")
