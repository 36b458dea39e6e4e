"""Reading the config: datasets, representations, descriptors, caches and compute settings from a composed
Hydra config, turned into the library's plain values. Nothing here evaluates or writes a report."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from specdesc import DESCRIPTORS, Descriptor, SpecdescError, build_descriptor
from specdesc.descriptors.base import setting_params
from specdesc.datasets import PerturbedDataset, as_point_clouds, build_dataset
from specdesc.features import FeatureSet
from specdesc.mesh.sampling import METHODS
from specdesc.operators import get_operator
from specdesc.perturbations import PERTURBATIONS, setting_tag
from specdesc.pipeline import compute_features, require_described
from specdesc.spectrum import SpectrumCache
from specdesc.store import cache_root

from .plugins import CONF_DIR, perturbation_node

log = logging.getLogger(__name__)


def plain(node) -> Any:
    """A config node as plain Python values (dicts, lists), interpolations resolved."""
    return OmegaConf.to_container(node, resolve=True) if isinstance(node, (DictConfig,)) else (
        OmegaConf.to_container(node, resolve=True) if OmegaConf.is_list(node) else node)


# --- datasets and representations -------------------------------------------------------------------
def dataset_from_cfg(cfg: DictConfig, node=None):
    """The dataset of a ``conf/dataset`` node (default: the run's ``dataset``)."""
    node = cfg.dataset if node is None else node
    return build_dataset(node.name, **(plain(node.get("params", {})) or {}))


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
    sampled as a point cloud (``pointcloud``: :func:`specdesc.datasets.as_point_clouds`)."""
    rep = representation_cfg(cfg) if rep is None else rep
    if rep.name == "mesh":
        return ds
    if rep.name == "pointcloud":
        if rep.method not in METHODS:
            raise SpecdescError(f"unknown representation.method {rep.method!r}; choose one of {', '.join(METHODS)}")
        return as_point_clouds(ds, rep.n_points, rep.method, seed=int(rep.seed), cache=mesh_cache_from_cfg(cfg))
    raise SpecdescError(f"unknown representation {rep.name!r}; known: mesh, pointcloud")


def cloud_representation(n_points: int, method: str, seed: int, surface_operator: str) -> DictConfig:
    """A ``pointcloud`` representation node made from a report's settings."""
    return OmegaConf.create({"name": "pointcloud", "n_points": int(n_points), "method": method, "seed": int(seed),
                             "surface_operator": surface_operator})


#: the mesh representation, with the operator the cotangent descriptors read on it
MESH = OmegaConf.create({"name": "mesh", "surface_operator": "cotangent"})


def representation_info(rep: DictConfig) -> dict:
    """What ``metrics.json`` records of a representation."""
    out = {"representation": rep.name}
    if rep.name == "pointcloud":
        out.update(n_points=rep.n_points, sampling=rep.method, sampling_seed=int(rep.seed))
    return out


def query_representation(cfg: DictConfig) -> DictConfig | None:
    """``task.query_representation`` (a ``conf/representation`` name) with ``task.query`` over it."""
    name = cfg.task.get("query_representation")
    if not name:
        return None
    rep = representation_cfg(cfg, name)
    over = {k: v for k, v in (plain(cfg.task.get("query")) or {}).items() if v is not None}
    return OmegaConf.merge(rep, over)


# --- transformations ---------------------------------------------------------------------------------
def transformation_cfg(name: str) -> DictConfig:
    """``conf/perturbation/<name>.yaml``, or for a registered transformation without one, its node from
    the registry (its five strengths): a transformation's name, its settings and seed."""
    path = CONF_DIR / "perturbation" / f"{name}.yaml"
    if not path.is_file():
        if name in PERTURBATIONS:
            return OmegaConf.create(perturbation_node(name))
        known = sorted(p.stem for p in (CONF_DIR / "perturbation").glob("*.yaml"))
        raise SpecdescError(f"unknown transformation {name!r}; known: {', '.join(known)}")
    return OmegaConf.load(path)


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


# --- descriptors -----------------------------------------------------------------------------------------
def descriptor_from_cfg(dcfg, kind: str | None = None, cloud_operator: str | None = None) -> Descriptor:
    """The descriptor of a ``descriptor`` node: ``name``, ``params``, ``operator``, ``operator_params``.

    ``operator: null`` (the default) reads the descriptor's own operator for ``kind`` of shape
    (:meth:`specdesc.Descriptor.for_kind`: cotangent on meshes, robust on point clouds, or
    ``cloud_operator``); an operator the user set is kept, and refused before any work where the
    shapes are of a kind it does not take.
    """
    params = dict(plain(dcfg.get("params", {})) or {})
    setting = dcfg.get("setting")
    if setting is not None:  # the named setting, then the parameters set away from the defaults
        defaults = DESCRIPTORS.get(dcfg.name).defaults()
        params = {**setting_params(dcfg.name, setting),
                  **{k: v for k, v in params.items() if k not in defaults or v != defaults[k]}}
    op = dcfg.get("operator")
    if op is not None:
        params["operator"] = op
    given = {k: v for k, v in (plain(dcfg.get("operator_params")) or {}).items() if v is not None}
    if given:  # the node lists every operator's parameters as null: keep the ones set
        params["operator_params"] = given
    d = build_descriptor(dcfg.name, **params)
    return d.for_kind(kind, cloud_operator) if op is None and kind is not None else d


def descriptor_for(name: str, rep: DictConfig | None = None, **params) -> Descriptor:
    """The registered descriptor ``name`` with ``params``, reading the operator that the descriptor
    says it reads on the representation's kind of shape (:meth:`specdesc.Descriptor.for_kind`)
    unless ``params`` names one."""
    d = build_descriptor(name, **params)
    if rep is not None and "operator" not in params:
        d = d.for_kind("pointcloud" if rep.name == "pointcloud" else "mesh",
                       cloud_operator=rep.get("surface_operator"))
    return d


def run_info(task: str, label: str, d: Descriptor, dataset: str, rep: DictConfig | None = None) -> dict:
    """The fields every task's ``metrics.json`` starts with (``experiments.collect`` tables them)."""
    rep = rep if rep is not None else OmegaConf.create({"name": "mesh"})
    req = d.request()
    # the parameters the operator used on this representation's kind of shape (not a point cloud's n_neighbors
    # on a mesh run)
    kind = "pointcloud" if rep.name == "pointcloud" else "mesh"
    used = req.spec.for_kind(kind) if hasattr(req, "spec") and kind in get_operator(d.operator).funcs \
        else req.operator_params
    return {"task": task, "descriptor": label, "operator": d.operator, "operator_params": used,
            "dataset": dataset, **representation_info(rep)}


def svm_kwargs(task) -> dict:
    """The linear SVM's settings of a task node, for :func:`specdesc.evaluation.classify` and ``compare``."""
    return {"n_splits": int(task.n_splits), "n_repeats": int(task.n_repeats), "seed": int(task.seed),
            "scale": bool(task.scale), "C": float(task.get("C", 1.0))}


# --- caches and compute ----------------------------------------------------------------------------------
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


def feature_cache_from_cfg(cfg: DictConfig):
    """Where descriptor outputs are cached (``compute.feature_cache: false`` turns it off alone)."""
    if not cfg.compute.get("feature_cache", True):
        return False
    return cache_dir_from_cfg(cfg, "features")


def mesh_cache_from_cfg(cfg: DictConfig):
    """Where perturbed meshes are cached."""
    return cache_dir_from_cfg(cfg, "meshes")


def check_disk(cfg: DictConfig, work: list, what: str) -> None:
    """Refuse before any work when ``work`` (pairs of a dataset and its descriptors, label -> Descriptor)
    would add more to the cache than its disk has free (:func:`specdesc.caches.estimate_bytes`)."""
    from specdesc.caches import check_free_space, estimate_bytes

    where = cache_dir_from_cfg(cfg, "spectra")
    if where is False:
        return
    root = where.parent if isinstance(where, Path) else cache_root()
    keep = cfg.compute.get("keep_vectors")
    need = sum(estimate_bytes(ds, descs, keep_vectors=keep, features=bool(cfg.compute.get("feature_cache", True)))
               for ds, descs in work)
    check_free_space(root, need, what)


def compute_kwargs(cfg: DictConfig) -> dict:
    """The run's compute settings as :func:`specdesc.pipeline.compute_features` takes them."""
    c = cfg.compute
    return {"n_jobs": int(c.n_jobs), "cache": cache_from_cfg(cfg), "check": bool(c.check), "progress": c.progress,
            "prefetch": list(c.get("prefetch") or []) or None, "backend": c.backend, "address": c.get("address"),
            "feature_cache": feature_cache_from_cfg(cfg), "keep_vectors": c.get("keep_vectors")}


def compute(cfg: DictConfig, descriptors: dict[str, Any], dataset=None, *, allow_empty: bool = False,
            vocabulary: "Vocabulary | None" = None) -> dict[str, FeatureSet]:
    """FeatureSets of ``descriptors`` (label -> Descriptor) on the configured dataset, with the run's
    compute settings; a descriptor that fails on every shape fails the run, unless ``allow_empty`` (a
    benchmark cell records it).

    A fitted descriptor not fitted yet is fitted first on ``vocabulary`` (required then); where the
    vocabulary is a held-out split of this dataset, its rows are the database's shapes only."""
    ds = dataset if dataset is not None else dataset_from_cfg(cfg)
    descriptors = dict(descriptors)
    unfitted = [label for label, d in descriptors.items() if needs_fit(d) and not d.is_fitted]
    if unfitted:
        if vocabulary is None:
            raise SpecdescError(f"{', '.join(unfitted)} must be fitted on training shapes, and this run names none")
        descriptors.update(fit_on(cfg, {label: descriptors[label] for label in unfitted}, vocabulary))
    feats = compute_features(ds, descriptors, **compute_kwargs(cfg))
    if vocabulary is not None and vocabulary.database is not None:
        for label, d in descriptors.items():
            if needs_fit(d):
                fs = feats[label]
                keep = set(vocabulary.database)
                feats[label] = fs.subset([n for n in fs.names if n in keep])
    if not allow_empty:
        require_described(feats, ds)
    return feats


# --- fitted descriptors: where they learn -----------------------------------------------------------------
def row_label(d) -> str:
    """How a report names descriptor ``d``'s row: its label, and for a bag its signature (``BoF (WKS)``)."""
    base = DESCRIPTORS.label(d.name)
    return f"{base} ({DESCRIPTORS.label(d.signature)})" if needs_fit(d) and hasattr(d, "signature") else base


def needs_fit(d) -> bool:
    """Whether ``d`` is a fitted descriptor (BoF, SS-BoF), which learns from training shapes."""
    return bool(getattr(d, "needs_fit", False))


@dataclass
class Vocabulary:
    """Where fitted descriptors learn: the training shapes (``names`` of ``dataset``, all when None), the
    database they leave when they are a split of the evaluated dataset, and how reports name them."""

    dataset: Any
    names: list[str] | None
    database: list[str] | None
    label: str


def vocabulary_of(cfg: DictConfig, ds, dname: str, spec=None, loaded: dict | None = None) -> Vocabulary:
    """The vocabulary set of the evaluated dataset ``ds`` (named ``dname``) under ``spec`` (default the run's
    ``vocabulary`` node): ``source`` a dataset name (another dataset: all its shapes; one of ``loaded``, or
    built by name) or ``split`` (a stratified held-out ``fraction`` of ``ds``, chosen by ``seed``, whose
    other shapes are the database); a mapping of dataset name -> source may set it per dataset."""
    from specdesc.evaluation.fitted import vocabulary_split

    spec = dict(plain(spec if spec is not None else cfg.get("vocabulary")) or {})
    source = spec.get("source", "split")
    per = spec.get("per_dataset") or {}
    source = per.get(dname, source)
    if source == "split":
        recs = ds.records()
        vocab, db = vocabulary_split([r.name for r in recs], [r.label for r in recs],
                                     fraction=float(spec.get("fraction", 0.5)), seed=int(spec.get("seed", 0)))
        return Vocabulary(ds, vocab, db, f"a held-out {len(vocab)} of {len(recs)} {dname} shapes (stratified, seed "
                                         f"{int(spec.get('seed', 0))}); retrieval among the other {len(db)}")
    if source == dname:
        raise SpecdescError(f"the vocabulary of {dname} cannot be {dname} itself (its database): name another "
                            "dataset, or vocabulary.source=split")
    other = (loaded or {}).get(source)
    if other is None:
        other = build_dataset(source, **dict(spec.get("params") or {}))
    return Vocabulary(other, None, None, f"all {len(other.records())} {source} shapes")


def fit_on(cfg: DictConfig, descriptors: dict[str, Any], vocabulary: Vocabulary) -> dict[str, Any]:
    """Fitted copies of the fitted descriptors ``descriptors`` (label -> Descriptor), each fitted on the
    vocabulary set alone, their samples in one pass (through the caches, so a second fit of the same set
    reads them)."""
    from specdesc.pipeline import fit_descriptors

    out = fit_descriptors(descriptors, vocabulary.dataset, names=vocabulary.names,
                          **{**compute_kwargs(cfg), "progress": False})
    for label in out:
        log.info("%s: fitted on %s", label, vocabulary.label)
    return out


def cv_splits(labels, *, n_splits: int, n_repeats: int, seed: int, **_) -> list:
    """The folds :func:`specdesc.evaluation.cross_validate` makes of ``labels`` with these settings."""
    import warnings

    import numpy as np
    from sklearn.model_selection import RepeatedStratifiedKFold

    cv = RepeatedStratifiedKFold(n_splits=n_splits, n_repeats=n_repeats, random_state=seed)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="The least populated class", category=UserWarning)
        return list(cv.split(np.zeros((len(labels), 1)), labels))


def fold_features(cfg: DictConfig, descriptors: dict[str, Any], ds) -> dict:
    """Fitted descriptors' features for the SVM (label -> Descriptor in, label -> fold features out): each
    fitted anew on every training fold (:class:`specdesc.fitting.FoldFeatures`), their samples in one pass."""
    from specdesc.fitting import fold_features as of_dataset

    return of_dataset(descriptors, ds, **{**compute_kwargs(cfg), "progress": False})
