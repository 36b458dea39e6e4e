"""Shared steps of the tasks: build datasets (in their representation) and descriptors from a config,
compute, write outputs."""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from specdesc import Descriptor, SpecdescError, build_descriptor
from specdesc.features import FeatureSet
from specdesc.pipeline import compute_features
from specdesc.datasets import build_dataset
from specdesc.operators import get_operator
from specdesc.datasets import PerturbedDataset
from specdesc.spectrum import SpectrumCache

log = logging.getLogger(__name__)

#: the config tree (``conf/``), where a representation named by a task option is read
CONF_DIR = Path(__file__).resolve().parents[1] / "conf"


def plain(node) -> Any:
    return OmegaConf.to_container(node, resolve=True) if isinstance(node, DictConfig) else node


def dataset_from_cfg(cfg: DictConfig, node=None):
    """The dataset of a ``conf/dataset/*.yaml`` node (default: the run's ``dataset``)."""
    node = cfg.dataset if node is None else node
    return build_dataset(node.name, **(plain(node.get("params", {})) or {}))


def representation_cfg(cfg: DictConfig, name: str | None = None) -> DictConfig:
    """The run's ``representation`` node, or (``name`` given) ``conf/representation/<name>.yaml``."""
    if name is None:
        rep = cfg.get("representation")
        return rep if rep is not None else OmegaConf.create({"name": "mesh", "surface_operator": "cotangent"})
    path = CONF_DIR / "representation" / f"{name}.yaml"
    if not path.is_file():
        known = sorted(p.stem for p in (CONF_DIR / "representation").glob("*.yaml"))
        raise SpecdescError(f"unknown representation {name!r}; known: {', '.join(known)}")
    return OmegaConf.load(path)


def represent(cfg: DictConfig, ds, rep: DictConfig | None = None):
    """``ds`` in the representation ``rep`` (default the run's): as it is (``mesh``), or every shape
    sampled as a point cloud (``pointcloud``), the clouds cached beside the perturbed meshes."""
    rep = representation_cfg(cfg) if rep is None else rep
    if rep.name == "mesh":
        return ds
    if rep.name == "pointcloud":
        from specdesc.mesh.sampling import METHODS

        if rep.method not in METHODS:
            raise SpecdescError(f"unknown representation.method {rep.method!r}; choose one of {', '.join(METHODS)}")
        out = PerturbedDataset(ds, "sample_points", {"n_points": rep.n_points, "method": rep.method},
                               seed=int(rep.seed), cache=mesh_cache_from_cfg(cfg))
        out.name = f"{ds.name} ({'all' if rep.n_points is None else rep.n_points} {rep.method} points)"
        out.shape_kind = "pointcloud"  # what its shapes are: checked against the descriptors before any work
        return out
    raise SpecdescError(f"unknown representation {rep.name!r}; known: mesh, pointcloud")


def representation_info(rep: DictConfig) -> dict:
    """What ``metrics.json`` records of a representation."""
    out = {"representation": rep.name}
    if rep.name == "pointcloud":
        out.update(n_points=rep.n_points, sampling=rep.method, sampling_seed=int(rep.seed))
    return out


def descriptor_from_cfg(dcfg, operator: str | None = None) -> Descriptor:
    """The descriptor of a ``conf/descriptor/*.yaml`` node: ``name``, ``params``, ``operator``, ``operator_params``.

    ``operator`` replaces the node's where the node keeps its yaml default (the representation's
    ``surface_operator``, an interpolation), not where the user set one: the query side of a
    cross-representation run reads its own representation's operator that way.
    """
    params = dict(plain(dcfg.get("params", {})) or {})
    if operator is not None and OmegaConf.is_interpolation(dcfg, "operator"):
        params["operator"] = operator
    elif dcfg.get("operator") is not None:
        params["operator"] = dcfg.operator
    given = {k: v for k, v in (plain(dcfg.get("operator_params")) or {}).items() if v is not None}
    if given:  # the yaml lists every operator's parameters as null: keep the ones set
        params["operator_params"] = given
    return build_descriptor(dcfg.name, **params)


def descriptor_for(name: str, rep: DictConfig | None = None, **params) -> Descriptor:
    """The registered descriptor ``name`` with ``params``; in a point-cloud representation, one whose
    default operator takes no point cloud (cotangent) reads the representation's
    ``surface_operator`` instead (robust), as the descriptor yamls do."""
    d = build_descriptor(name, **params)
    if rep is not None and rep.name == "pointcloud" and "operator" not in params \
            and "pointcloud" not in get_operator(d.operator).kinds:
        d = build_descriptor(name, **params, operator=rep.surface_operator)
    return d


def run_info(task: str, label: str, d: Descriptor, dataset: str, rep: DictConfig | None = None) -> dict:
    """The fields every task's ``metrics.json`` starts with (``experiments.collect`` tables them)."""
    req = d.request()
    return {"task": task, "descriptor": label, "operator": d.operator,
            "operator_params": req.operator_params if req is not None else d.operator_params, "dataset": dataset,
            **representation_info(rep if rep is not None else OmegaConf.create({"name": "mesh"}))}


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


def compute(cfg: DictConfig, descriptors: dict[str, Any], dataset=None, *, allow_empty: bool = False
            ) -> dict[str, FeatureSet]:
    """FeatureSets of ``descriptors`` (label -> Descriptor) on the configured dataset; a descriptor
    that fails on every shape fails the run, unless ``allow_empty`` (a benchmark cell records it)."""
    ds = dataset if dataset is not None else dataset_from_cfg(cfg)
    kind = getattr(ds, "shape_kind", None)
    for label, d in descriptors.items():  # an operator that refuses the dataset's shapes fails before any work
        if kind is not None and not isinstance(d, str):
            try:
                get_operator(d.operator).check_kind(kind)
            except SpecdescError as exc:
                raise SpecdescError(f"{label} on {ds.name}: {exc} (Hydra: descriptor.operator=NAME, or leave the "
                                    f"descriptor's operator unset under representation=pointcloud)") from None
    c = cfg.compute
    feats = compute_features(
        ds, descriptors, n_jobs=int(c.n_jobs), cache=cache_from_cfg(cfg), check=bool(c.check),
        progress=c.progress, prefetch=list(c.get("prefetch") or []) or None, backend=c.backend,
        address=c.get("address"),
    )
    for label, fs in feats.items():
        if len(ds) and fs.n_shapes == 0 and not allow_empty:  # nothing to evaluate: the run fails, saying why
            reasons = "; ".join(sorted({f"{f.stage}: {f.error}" for f in fs.failures})[:3])
            raise SpecdescError(f"every one of the {len(ds)} shapes of {ds.name or 'the dataset'} failed for "
                                f"{label} (first reasons: {reasons})")
    return feats


def write_features(fs: FeatureSet, outdir: Path, stem: str = "features") -> None:
    fs.save(outdir / f"{stem}.npz")
    fs.write_failures(outdir / ("failures.csv" if stem == "features" else f"failures_{stem}.csv"))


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


def load_task_datasets(cfg: DictConfig, notes: list[str]) -> dict:
    """The task's datasets (``conf/dataset`` nodes under ``task.datasets``), plus McGill when
    ``task.mcgill_root`` is set; one that cannot be loaded is noted and skipped."""
    nodes = dict(cfg.task.get("datasets") or {})
    names = list(nodes) + (["mcgill"] if cfg.task.get("mcgill_root") else [])
    out = {}
    for dname in names:
        try:
            out[dname] = (dataset_from_cfg(cfg, nodes[dname]) if dname in nodes
                          else build_dataset("mcgill", root=cfg.task.mcgill_root))
        except SpecdescError as exc:
            notes.append(f"{dname} skipped: {exc}")
            log.warning("%s skipped: %s", dname, exc)
    return out
