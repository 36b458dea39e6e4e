"""On-disk feature cache: one descriptor's output for one shape, so that a rerun reads features, not spectra.

An entry is named by the SHA-256 of

- the shape's content key (:meth:`specdesc.datasets.Dataset.content_key`: the source file's bytes, or a
  generated shape's recipe, and the transformation with its parameters and seed), known before the shape
  is read;
- the descriptor's registry name, its parameters and its resolved operator spec;
- a digest of the code that made it: every module of the installed ``specdesc`` package and the module
  of the descriptor's class (a plugin outside the package). Changing any of it, by an upgrade or an edit
  in a checkout, makes every entry a miss: a cached feature is never older than the code that would
  compute it now.

Only successes are stored: a failure is recomputed on the next run (it may have been a missing file or a
full disk). Entries live in a :class:`~specdesc.store.NpzStore` beside the spectra.
"""

from __future__ import annotations

import functools
import hashlib
import inspect
import os
from pathlib import Path
from typing import Any

import numpy as np

from .store import NpzStore, cache_root, store_key

#: bump when the meaning of a cached feature changes in a way the code digest does not see
FEATURE_VERSION = 1


def default_feature_dir() -> Path:
    """``$SPECDESC_CACHE/features`` if set, else ``~/.cache/specdesc/features``."""
    return cache_root() / "features"


@functools.lru_cache(maxsize=None)
def package_digest() -> str:
    """SHA-256 of every ``.py`` file of the installed specdesc package (paths and bytes), computed once."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for p in sorted(root.rglob("*.py")):
        h.update(str(p.relative_to(root)).encode())
        h.update(p.read_bytes())
    return h.hexdigest()


@functools.lru_cache(maxsize=None)
def _module_digest(cls: type) -> str:
    """SHA-256 of the source files of ``cls`` and its bases that lie outside the specdesc package."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for c in cls.__mro__:
        try:
            f = Path(inspect.getfile(c)).resolve()
        except (TypeError, OSError):  # builtins, or a class defined in a notebook cell
            h.update(c.__qualname__.encode())
            continue
        if root in f.parents or not f.exists():
            continue
        h.update(f.read_bytes())
    return h.hexdigest()


def descriptor_identity(d) -> dict[str, Any]:
    """What a descriptor's output depends on besides the shape: name, class, parameters, operator spec, code."""
    req = d.request()
    cls = type(d)
    return {"name": d.name, "class": f"{cls.__module__}.{cls.__qualname__}", "params": d.get_params(),
            "spec": str(req.spec), "spec_params": req.spec.params, "code": package_digest(),
            "plugin_code": _module_digest(cls)}


def feature_key(content_key: str, d) -> str:
    return store_key(FEATURE_VERSION, shape=content_key, descriptor=descriptor_identity(d))


class FeatureCache:
    """A directory of cached descriptor outputs.

    Parameters
    ----------
    root : path, optional
        Default :func:`default_feature_dir`.
    """

    def __init__(self, root: str | os.PathLike | None = None):
        self.root = Path(root) if root is not None else default_feature_dir()
        self._store = NpzStore(self.root, "feature")

    def load(self, key: str) -> np.ndarray | None:
        def reader(meta: dict, z) -> np.ndarray:
            x = np.array(z["x"], dtype=np.float64)
            if x.ndim != 1 or not np.isfinite(x).all():
                raise ValueError("not a finite feature vector")
            return x

        return self._store.read(key, reader)

    def store(self, key: str, x: np.ndarray, *, shape: str, descriptor: str, dataset: str | None = None) -> None:
        self._store.write(key, {"shape": shape, "descriptor": descriptor, "dataset": dataset}, x=np.asarray(x))

    def clear(self) -> int:
        return self._store.clear()


def resolve_feature_cache(feature_cache, cache) -> FeatureCache | None:
    """``feature_cache`` as a FeatureCache or None. None follows ``cache`` (the spectrum cache): on at the
    default place when that is ``True``, off otherwise (off, or a spectrum cache of its own place, for
    which the features' place is not known: give it as a path); True, False or a path say so directly."""
    if feature_cache is None:
        feature_cache = cache is True
    if feature_cache is True:
        return FeatureCache()
    if feature_cache is False:
        return None
    if isinstance(feature_cache, FeatureCache):
        return feature_cache
    return FeatureCache(feature_cache)
