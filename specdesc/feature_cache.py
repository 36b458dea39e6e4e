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
    """``$SPECDESC_CACHE/features`` if set, else ``~/.cache/specdesc/features``.

    That is ``features/`` under :func:`specdesc.store.cache_root` (so ``$XDG_CACHE_HOME/specdesc/features``
    where ``XDG_CACHE_HOME`` is set); the folder is not created here.

    Returns
    -------
    pathlib.Path
        The default folder of the feature cache.

    Examples
    --------
    >>> import os
    >>> from unittest import mock
    >>> with mock.patch.dict(os.environ, {"SPECDESC_CACHE": "/data/specdesc-cache"}):
    ...     print(default_feature_dir().as_posix())
    /data/specdesc-cache/features
    """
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
    """What a descriptor's output depends on besides the shape: name, class, parameters, operator spec, code.

    Parameters
    ----------
    d : Descriptor
        A built descriptor (its :meth:`~specdesc.Descriptor.request` gives the operator spec).

    Returns
    -------
    dict
        ``name`` (registry name), ``class`` (dotted class name), ``params``
        (:meth:`~specdesc.Descriptor.get_params`), ``spec`` (the resolved operator spec as a string),
        ``spec_params`` (its parameters, a sorted tuple of pairs), ``code`` (the SHA-256 of the specdesc
        package's ``.py`` files) and ``plugin_code`` (the SHA-256 of the source files of the descriptor's
        class and bases outside the package); for a fitted descriptor also ``fitted``, its state's digest
        (:meth:`~specdesc.descriptors.fitted.FittedDescriptor.state_digest`).

    Examples
    --------
    >>> import specdesc
    >>> ident = descriptor_identity(specdesc.build_descriptor("shapedna", n_eigs=5))
    >>> sorted(ident)
    ['class', 'code', 'name', 'params', 'plugin_code', 'spec', 'spec_params']
    >>> ident["class"], ident["spec"], len(ident["code"])
    ('specdesc.descriptors.shapedna.ShapeDNA', "cotangent(mass='voronoi')", 64)
    """
    req = d.request()
    cls = type(d)
    ident = {"name": d.name, "class": f"{cls.__module__}.{cls.__qualname__}", "params": d.get_params(),
             "spec": str(req.spec), "spec_params": req.spec.params, "code": package_digest(),
             "plugin_code": _module_digest(cls)}
    if getattr(d, "needs_fit", False):  # a fitted descriptor's outputs depend on what it was fitted on
        ident["fitted"] = d.state_digest()
    return ident


def feature_key(content_key: str, d) -> str:
    """The feature cache's key of descriptor ``d``'s output on the shape whose content key is ``content_key``.

    Parameters
    ----------
    content_key : str
        The shape's content key (:meth:`specdesc.datasets.Dataset.content_key`).
    d : Descriptor
        A built descriptor: its :func:`descriptor_identity` goes into the key.

    Returns
    -------
    str
        The SHA-256 (64 hex digits) of the content key, the descriptor's identity and
        :data:`FEATURE_VERSION`.

    Examples
    --------
    >>> import specdesc
    >>> d = specdesc.build_descriptor("shapedna", n_eigs=5)
    >>> key = feature_key("shape-0", d)
    >>> len(key), key == feature_key("shape-0", d), key == feature_key("shape-1", d)
    (64, True, False)
    >>> key == feature_key("shape-0", specdesc.build_descriptor("shapedna", n_eigs=6))
    False
    """
    return store_key(FEATURE_VERSION, shape=content_key, descriptor=descriptor_identity(d))


class FeatureCache:
    """A directory of cached descriptor outputs.

    Each entry is one finite 1-D feature vector under a :func:`feature_key`, in a
    :class:`~specdesc.store.NpzStore`.

    Parameters
    ----------
    root : str or os.PathLike, optional
        The cache's folder. Default :func:`default_feature_dir`.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     cache = FeatureCache(d)
    ...     cache.store("ab12", np.array([1.0, 2.0]), shape="s0", descriptor="shapedna")
    ...     print(cache.load("ab12"), cache.load("cd34"))
    [1. 2.] None
    """

    def __init__(self, root: str | os.PathLike | None = None):
        self.root = Path(root) if root is not None else default_feature_dir()
        self._store = NpzStore(self.root, "feature")

    def load(self, key: str) -> np.ndarray | None:
        """The cached feature vector of ``key``, or None.

        An entry that does not hold a finite 1-D vector is logged as unreadable and is a miss.

        Parameters
        ----------
        key : str
            A :func:`feature_key`.

        Returns
        -------
        (n_features,) float64 array or None
            The vector; None when there is no readable entry.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     cache = FeatureCache(d)
        ...     print(cache.load("ab12"))
        ...     cache.store("ab12", [3, 4], shape="s0", descriptor="hks")
        ...     x = cache.load("ab12")
        ...     print(x, x.dtype)
        None
        [3. 4.] float64
        """
        def reader(meta: dict, z) -> np.ndarray:
            x = np.array(z["x"], dtype=np.float64)
            if x.ndim != 1 or not np.isfinite(x).all():
                raise ValueError("not a finite feature vector")
            return x

        return self._store.read(key, reader)

    def store(self, key: str, x: np.ndarray, *, shape: str, descriptor: str, dataset: str | None = None) -> None:
        """Write ``x`` as the entry ``key`` (atomically; an unwritable folder is logged, not raised).

        The vector is stored as given: one that :meth:`load` would refuse (not 1-D, or not finite) is
        written all the same, and read back as a miss.

        Parameters
        ----------
        key : str
            A :func:`feature_key`.
        x : (n_features,) array_like
            The descriptor's output.
        shape : str
            The shape's name, recorded in the entry (for listings).
        descriptor : str
            The descriptor's name, recorded likewise.
        dataset : str, optional
            The dataset's name, recorded likewise.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     cache = FeatureCache(d)
        ...     cache.store("ab12", np.zeros(3), shape="s0", descriptor="hks", dataset="synthetic")
        ...     print(cache.load("ab12").shape)
        (3,)
        """
        self._store.write(key, {"shape": shape, "descriptor": descriptor, "dataset": dataset}, x=np.asarray(x))

    def clear(self) -> int:
        """Delete every entry.

        Returns
        -------
        int
            How many were deleted.

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     cache = FeatureCache(d)
        ...     cache.store("ab12", np.ones(2), shape="s0", descriptor="hks")
        ...     print(cache.clear(), cache.load("ab12"))
        1 None
        """
        return self._store.clear()


def resolve_feature_cache(feature_cache, cache) -> FeatureCache | None:
    """``feature_cache`` as a FeatureCache or None. None follows ``cache`` (the spectrum cache): on at the
    default place when that is ``True``, off otherwise (off, or a spectrum cache of its own place, for
    which the features' place is not known: give it as a path); True, False or a path say so directly.

    Parameters
    ----------
    feature_cache : bool, str, os.PathLike, FeatureCache or None
        True: a cache at :func:`default_feature_dir`; False: none; a path: a cache there; a
        FeatureCache: itself; None: as ``cache`` says.
    cache : bool, str, os.PathLike, SpectrumCache or None
        The spectrum cache setting; only whether it is ``True`` is read, and only when ``feature_cache``
        is None.

    Returns
    -------
    FeatureCache or None
        None when features are not cached.

    Examples
    --------
    >>> print(resolve_feature_cache(None, False), resolve_feature_cache(None, "/tmp/spectra"))
    None None
    >>> resolve_feature_cache(None, True).root == default_feature_dir()
    True
    >>> resolve_feature_cache("/tmp/features", False).root.as_posix()
    '/tmp/features'
    """
    if feature_cache is None:
        feature_cache = cache is True
    if feature_cache is True:
        return FeatureCache()
    if feature_cache is False:
        return None
    if isinstance(feature_cache, FeatureCache):
        return feature_cache
    return FeatureCache(feature_cache)
