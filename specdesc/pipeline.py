"""The batch pipeline: descriptors for a whole dataset, shapes in parallel, spectra shared and cached,
failures isolated.

:func:`compute_features` maps every shape of a dataset to every requested descriptor. Work is
spread over processes with joblib (``n_jobs``); within a shape, descriptors that read the same
operator share one eigen-solve, and spectra come from the on-disk cache when present. A shape that
fails (unreadable file, failed solve, descriptor error) is recorded with the stage and the error
and left out of that descriptor's matrix; the run goes on.
"""

from __future__ import annotations

import contextlib
import logging
import time
import traceback
from pathlib import Path
from typing import Any, Iterable, Mapping

import numpy as np

from ._optional import require
from ._plugins import ensure_plugins, loaded_plugins
from .descriptors.base import Descriptor, descriptor_labels
from .errors import SpecdescError
from .features import Failure, FeatureSet, align  # noqa: F401  (re-exported: the pipeline's results)
from .caches import check_free_space, estimate_bytes
from .feature_cache import FeatureCache, feature_key, resolve_feature_cache
from .spectrum.cache import SpectrumCache
from .spectrum.compute import add_solve_counts, resolve_cache, solve_counts
from .spectrum.request import SpectrumRequest, serve

log = logging.getLogger(__name__)

BACKENDS = ("joblib", "serial", "dask")


def describe_shape(dataset, record, items: list[tuple[str, Descriptor]], *, cache=True, check=False,
                   prefetch: list[SpectrumRequest] | None = None, features: FeatureCache | None = None,
                   keys: dict[str, str] | None = None) -> tuple[str, dict[str, Any]]:
    """Every descriptor of one dataset record: label -> array, or label -> Failure.

    With a feature cache and ``keys`` (label -> feature key), each success is stored under its key.
    The descriptors share their solves (:func:`~specdesc.spectrum.request.serve`). A shape that fails
    does not raise: each descriptor it could not give gets a :class:`~specdesc.features.Failure` (a
    failed load: one Failure of descriptor ``"*"`` for every label; a non-finite vector is a failure
    too), and the failure is logged as a warning.

    Parameters
    ----------
    dataset : Dataset
        Loads the shape (:meth:`~specdesc.datasets.Dataset.load`); its name labels the cached features.
    record : ShapeRecord
        The shape.
    items : list of (str, Descriptor)
        Label and built descriptor pairs (:func:`~specdesc.descriptors.base.descriptor_labels`).
    cache : bool, path or SpectrumCache, default True
        The spectrum cache (see :func:`specdesc.compute_spectrum`).
    check : bool, default False
        Verify every eigenvalue count by Sylvester's law of inertia.
    prefetch : list of SpectrumRequest, optional
        Further spectrum needs added to the solves of the same operator (see :func:`compute_features`).
    features : FeatureCache, optional
        Where the successes are stored (with ``keys``).
    keys : dict of str to str, optional
        Label -> feature key; a label without one is not stored.

    Returns
    -------
    tuple of (str, dict)
        The record's name, and label -> (d,) float64 array or Failure, for every label of ``items``.

    Examples
    --------
    >>> from specdesc import build_descriptor
    >>> from specdesc.datasets import ShapeRecord, Synthetic
    >>> ds = Synthetic(n_classes=1, per_class=2)
    >>> items = [("dna", build_descriptor("shapedna")), ("dna5", build_descriptor("shapedna", n_eigs=5))]
    >>> name, out = describe_shape(ds, ds.records()[0], items, cache=False)
    >>> name, {label: x.shape for label, x in out.items()}
    ('capsule0', {'dna': (33,), 'dna5': (5,)})
    >>> name, out = describe_shape(ds, ShapeRecord("ghost", "capsule"), items, cache=False)
    >>> out["dna"].stage, out["dna"].error
    ('load', "record 'ghost' has no file and Synthetic cannot generate it")
    """
    out: dict[str, Any] = {}
    try:
        mesh = dataset.load(record)
    except Exception as exc:
        f = _failure(record.name, "*", "load", exc)
        return record.name, {label: f for label, _ in items}
    spectra = serve(mesh, [d.request() for _, d in items], cache=cache, check=check, prefetch=prefetch,
                    errors="return")
    for (label, d), spec in zip(items, spectra):
        if isinstance(spec, BaseException):
            out[label] = _failure(record.name, label, "spectrum", spec)
            continue
        try:
            x = d(spec)
            if not np.isfinite(x).all():
                raise SpecdescError("descriptor has non-finite values", record.name)
            out[label] = x
        except Exception as exc:
            out[label] = _failure(record.name, label, "descriptor", exc)
            continue
        if features is not None and keys and keys.get(label):
            features.store(keys[label], x, shape=record.name, descriptor=label, dataset=dataset.name or None)
    return record.name, out


class _Recorder(logging.Handler):
    def __init__(self):
        super().__init__(logging.INFO)
        self.records: list[tuple[str, int, str]] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.records.append((record.name, record.levelno, record.getMessage()))


def _describe_in_worker(dataset, record, items, plugins=None, **kw) -> tuple[str, dict[str, Any], list]:
    """:func:`describe_shape` in a worker process, returning what specdesc logged there (INFO and
    above: cleaning reports, solver fallbacks, failures) so that the parent's log holds it, and how
    its solves went (:func:`~specdesc.spectrum.compute.solve_counts`), for the parent's counts. The
    parent's plugin modules (``plugins``, :func:`specdesc.load_plugins`) are imported first: an operator
    or a transformation is named by a string, which imports nothing when it is unpickled."""
    ensure_plugins(plugins)
    logger = logging.getLogger("specdesc")
    rec, level, propagate = _Recorder(), logger.level, logger.propagate
    logger.addHandler(rec)
    logger.setLevel(logging.INFO)
    logger.propagate = False  # the worker has no log of its own to write to
    before = solve_counts()
    try:
        name, out = describe_shape(dataset, record, items, **kw)
    finally:
        logger.removeHandler(rec)
        logger.setLevel(level)
        logger.propagate = propagate
    after = solve_counts()
    delta = {k: v - before.get(k, 0) for k, v in after.items() if v != before.get(k, 0)}
    return name, out, rec.records, delta


@contextlib.contextmanager
def _sigint_ignored():
    """SIGINT ignored while the block runs (in the main thread; elsewhere a no-op)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


def quiet_worker() -> None:
    """A worker process ignores SIGINT: on Ctrl-C the parent stops the run and its workers, and says so
    in one line, instead of every worker printing a KeyboardInterrupt traceback.

    The initializer of the joblib (loky) workers of :func:`compute_features`; it sets the calling
    process's SIGINT handler to "ignore" (from the main thread only, as :func:`signal.signal` requires).

    Examples
    --------
    >>> import signal
    >>> before = signal.getsignal(signal.SIGINT)
    >>> quiet_worker()
    >>> signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    True
    >>> _ = signal.signal(signal.SIGINT, before)  # this process is no worker: Ctrl-C back
    """
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _failure(name: str, descriptor: str, stage: str, exc: BaseException) -> Failure:
    if isinstance(exc, SpecdescError):
        msg = str(exc)
    else:  # an unexpected error: keep where it came from
        tb = traceback.extract_tb(exc.__traceback__)
        where = f" at {Path(tb[-1].filename).name}:{tb[-1].lineno}" if tb else ""
        msg = f"{type(exc).__name__}: {exc}{where}"
    log.warning("%s failed (%s, %s): %s", name, descriptor, stage, msg)
    return Failure(name, descriptor, stage, msg)


def compute_features(
    dataset,
    descriptors: Iterable[str | Descriptor] | Mapping[str, str | Descriptor],
    *,
    n_jobs: int = 1,
    cache=True,
    check: bool = False,
    progress: bool | None = None,
    prefetch: Iterable[str | Descriptor] | None = None,
    backend: str = "joblib",
    address: str | None = None,
    feature_cache=None,
    keep_vectors: bool | None = None,
) -> dict[str, FeatureSet]:
    """Descriptor matrices of a dataset, one FeatureSet per descriptor.

    Parameters
    ----------
    dataset : Dataset
        The shapes, loaded one at a time (in the workers).
    descriptors : names, instances, or a mapping label -> name/instance
        Labels default to the registry names (a repeated name gets ``#2``, ``#3``...).
    n_jobs : int, default 1
        Worker processes (joblib/loky); -1 for one per core. Each solve is single-threaded.
    cache : bool or path, default True
        The spectrum cache (see :func:`specdesc.compute_spectrum`).
    check : bool, default False
        Verify every eigenvalue count by Sylvester's law of inertia.
    progress : bool, optional
        Show a progress bar; default: when there are more than 20 shapes.
    prefetch : descriptor names or instances, optional
        Descriptors whose spectrum needs are added to every solve of the same operator and
        parameters, so that later runs of those descriptors (a Hydra multirun, say) find their
        spectra cached. A prefetch never makes a shape fail that the descriptors asked for can
        describe (see :func:`~specdesc.spectrum.solve_requests`).
    backend : {"joblib", "serial", "dask"}
        ``dask`` sends the per-shape work to a Dask cluster: the scheduler at ``address`` when
        given (an existing cluster: Slurm or PBS through dask-jobqueue, Kubernetes, ...), else a
        ``LocalCluster`` of ``n_jobs`` single-threaded worker processes, closed afterwards. Results,
        failure isolation and the on-disk cache are the same as with joblib (the cache directory
        must be shared by the workers).
    address : str, optional
        Dask scheduler address, e.g. ``tcp://10.0.0.5:8786``.
    feature_cache : bool or path, optional
        The feature cache (:mod:`specdesc.feature_cache`): every descriptor output of every shape,
        keyed by the shape's content (and transformation), the descriptor's parameters and operator
        spec, and the code. A shape whose every descriptor is cached is not read at all; a new
        descriptor computes only its own row. Default: on (``$SPECDESC_CACHE/features``) when
        ``cache`` is True, off when it is off or a spectrum cache of its own (then give a path).
    keep_vectors : bool, optional
        Whether the spectrum cache keeps eigenvectors (eigenvalues are always kept). Default: yes for a
        dataset's own shapes, no for a ``transformed`` dataset's (transformations, point sampling),
        whose features are cached instead.

    Returns
    -------
    dict of str to FeatureSet
        Label -> its feature set (rows in dataset order, failures listed), in the order given.

    Raises
    ------
    SpecdescError
        Before any work: a bad descriptor parameter, an operator that refuses the dataset's kind of shape,
        two records of one name (:func:`check_unique_names`), an unknown ``backend``, an ``n_jobs`` that is
        not a non-zero integer, or too little disk space for the caches (:func:`specdesc.caches.check_free_space`).
        After: a descriptor that returned vectors of different lengths. A shape that fails does not raise
        (see :func:`require_described`).

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> ds = Synthetic(n_classes=2, per_class=2)
    >>> feats = compute_features(ds, ["shapedna"], cache=False)
    >>> fs = feats["shapedna"]
    >>> fs.X.shape, fs.names.tolist(), fs.n_failed
    ((4, 33), ['capsule0', 'capsule1', 'spindle0', 'spindle1'], 0)
    >>> try:
    ...     compute_features(ds, ["shapedna"], cache=False, n_jobs=0)
    ... except SpecdescError as e:
    ...     print(e)
    n_jobs must be a number of worker processes (1, 2, ...; -1 for one per core), got 0 (Hydra: compute.n_jobs=2)
    """
    items = descriptor_labels(descriptors)
    for label, d in items:
        if getattr(d, "needs_fit", False) and not d.is_fitted:
            raise SpecdescError(f"{label} is fitted on training shapes and has not been: fit it on shapes that are not "
                                "evaluated first (specdesc.fit_descriptor(d, dataset, names=...))")
    pre = [r for _, d in descriptor_labels(list(prefetch)) if isinstance(r := d.request(), SpectrumRequest)] \
        if prefetch else None
    kind = getattr(dataset, "kind", None)
    for label, d in items:
        d.request()  # fail on bad parameters before any work
        if kind is not None:  # and on an operator that refuses the dataset's kind of shape, or a parameter
            try:             # that its function for that kind does not take (it would be ignored)
                d.check_kind(kind)
            except SpecdescError as exc:
                raise SpecdescError(f"{label} on {dataset.name or 'the dataset'}: {exc.fault}") from None
    records = dataset.records()
    check_unique_names(dataset, records)
    if backend not in BACKENDS:
        raise SpecdescError(f"unknown compute backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if isinstance(n_jobs, bool) or not isinstance(n_jobs, (int, np.integer)) or n_jobs == 0:
        raise SpecdescError(f"n_jobs must be a number of worker processes (1, 2, ...; -1 for one per core), got "
                            f"{n_jobs!r} (Hydra: compute.n_jobs=2)")
    show = progress if progress is not None else len(records) > 20
    t0 = time.perf_counter()
    spectra = _spectrum_store(cache, dataset, keep_vectors)
    features = resolve_feature_cache(feature_cache, cache)
    results, todo = _cached_features(dataset, records, items, features)
    n_hits = sum(len(items) - len(t[1]) for t in todo.values()) + len(items) * (len(records) - len(todo))
    if todo and spectra is not False:
        need = estimate_bytes(dataset, {l: d for l, d in items}, records=[r for r, _, _ in todo.values()],
                              keep_vectors=spectra.keep_vectors, features=features is not None)
        check_free_space(spectra.root, need, f"describing {len(todo)} shapes of {dataset.name or 'the dataset'}")
    what = ", ".join(l for l, _ in items) if len(items) <= 8 else f"{len(items)} descriptors"
    bar = _progress(len(todo), show and len(todo) > 0, f"{dataset.name or 'dataset'}: {what}")
    kw = {"cache": spectra, "check": check, "prefetch": pre, "features": features}
    plugins = loaded_plugins()
    jobs = [(r, its, keys) for r, its, keys in todo.values()]
    with _logging_beside(bar):
        if backend == "serial" or n_jobs == 1 or len(jobs) <= 1:
            done = (describe_shape(dataset, r, its, keys=keys, **kw) + ([], None) for r, its, keys in jobs)
        elif backend == "dask":
            done = _dask_map(dataset, jobs, n_jobs=n_jobs, address=address, plugins=plugins, **kw)
        else:
            from joblib import Parallel, delayed, parallel_config

            with parallel_config(backend="loky", initializer=quiet_worker):  # Ctrl-C is the parent's to handle
                par = Parallel(n_jobs=n_jobs, return_as="generator_unordered")
            with _sigint_ignored():  # workers spawned now inherit it, so none is interrupted while it starts
                done = par(delayed(_describe_in_worker)(dataset, r, its, plugins, keys=keys, **kw)
                           for r, its, keys in jobs)
        for name, out, logged, counts in done:
            for logger, level, msg in logged:  # what the worker logged, into this process's log
                logging.getLogger(logger).log(level, "%s", msg)
            if counts:  # how the worker's solves went, into this process's counts
                add_solve_counts(counts)
            results.setdefault(name, {}).update(out)
            bar.update(1)
    bar.close()
    if n_hits:
        add_solve_counts({"features": n_hits})  # descriptor outputs read from the feature cache
    cached = f" ({n_hits} of {len(records) * len(items)} features from the cache)" if n_hits else ""
    log.info("described %d shapes in %.1f s%s", len(records), time.perf_counter() - t0, cached)
    return {label: _collect(label, d, records, results) for label, d in items}


def fit_descriptor(descriptor, dataset, *, names=None, **kw):
    """A fitted descriptor's copy, fitted on the shapes ``names`` of ``dataset`` (all of them by default).

    The training shapes' samples (:meth:`~specdesc.descriptors.fitted.FittedDescriptor.sampler`) are
    computed as any descriptor's features are (``kw`` as :func:`compute_features` takes it: ``n_jobs``,
    ``cache``, ...; cached, in parallel, failures reported); the shapes outside ``names`` are not read at
    all. A training shape that fails is left out of the fit and logged.

    Parameters
    ----------
    descriptor : str or FittedDescriptor
        A registered fitted descriptor's name, or an instance (it is not changed: a copy is fitted).
    dataset : Dataset
        Where the training shapes are.
    names : iterable of str, optional
        The training shapes' record names; default every shape of ``dataset``.
    **kw
        Passed on to :func:`compute_features`.

    Returns
    -------
    FittedDescriptor
        The fitted copy; its ``fitted_on_`` names the shapes it read.

    Raises
    ------
    SpecdescError
        The descriptor is not a fitted one, a name is not a record of the dataset, or no training shape
        could be sampled.

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> ds = Synthetic(n_classes=2, per_class=2)
    >>> d = fit_descriptor("bof", ds, names=["capsule0", "spindle0"], cache=False)
    >>> d.fitted_on_, d.state_["words"].shape
    (['capsule0', 'spindle0'], (48, 8))
    """
    return fit_descriptors({"d": descriptor}, dataset, names=names, **kw)["d"]


def fit_descriptors(descriptors, dataset, *, names=None, **kw) -> dict:
    """:func:`fit_descriptor` of several fitted descriptors on the same training shapes, their samples
    computed in one pass (each training shape loaded once for all of them).

    Parameters
    ----------
    descriptors : mapping of str to (str or FittedDescriptor)
        Label -> a registered fitted descriptor's name, or an instance (not changed: a copy is fitted).
    dataset : Dataset
        Where the training shapes are.
    names : iterable of str, optional
        The training shapes' record names; default every shape of ``dataset``.
    **kw
        Passed on to :func:`compute_features`.

    Returns
    -------
    dict of str to FittedDescriptor
        Label -> its fitted copy, in the order given.

    Raises
    ------
    SpecdescError
        As :func:`fit_descriptor`, naming the descriptor.

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> fitted = fit_descriptors({"bag": "bof", "pairs": "ssbof"}, Synthetic(n_classes=2, per_class=2), cache=False)
    >>> {k: d.state_["words"].shape for k, d in fitted.items()}
    {'bag': (48, 8), 'pairs': (16, 8)}
    """
    from .descriptors.base import build_descriptor

    todo = {}
    for label, descriptor in descriptors.items():
        d = build_descriptor(descriptor)
        if not getattr(d, "needs_fit", False):
            raise SpecdescError(f"{d.name or type(d).__name__} is not a fitted descriptor: it needs no training shapes")
        todo[label] = d.unfitted()
    train = dataset if names is None else dataset.select(names)
    samples = compute_features(train, {label: d.sampler() for label, d in todo.items()}, **kw)
    out = {}
    for label, d in todo.items():
        fs = samples[label]
        for f in fs.failures:
            log.warning("%s: left out of %s's fit (%s: %s)", f.name, d.name, f.stage, f.error)
        if fs.n_shapes == 0:
            raise SpecdescError(f"{d.name}: none of the {len(train.records())} training shapes could be sampled")
        out[label] = d.fit(fs)
    return out


def _spectrum_store(cache, dataset, keep_vectors: bool | None):
    """The spectrum cache the workers write to: ``cache`` resolved, not keeping eigenvectors when the
    policy (``keep_vectors``, by default: not for a transformed dataset) says so."""
    store = resolve_cache(cache)
    if store is None:
        return False
    keep = not getattr(dataset, "transformed", False) if keep_vectors is None else bool(keep_vectors)
    return SpectrumCache(store.root, keep_vectors=keep and store.keep_vectors, dataset=dataset.name or None)


def _cached_features(dataset, records, items, features: FeatureCache | None):
    """(results, todo): the cached features of each record (name -> {label: x}), and for each record
    with something left to compute, ``(record, items left, label -> feature key)``."""
    results: dict[str, dict[str, Any]] = {}
    todo: dict[str, tuple] = {}
    for r in records:
        ck = None
        if features is not None:
            try:
                ck = dataset.content_key(r)
            except OSError:  # an unreadable file: the load fails and says so
                ck = None
        if ck is None:
            todo[r.name] = (r, items, {})
            continue
        keys = {label: feature_key(ck, d) for label, d in items}
        have = {label: x for label, x in ((label, features.load(keys[label])) for label, _ in items) if x is not None}
        results[r.name] = have
        left = [(label, d) for label, d in items if label not in have]
        if left:
            todo[r.name] = (r, left, {label: keys[label] for label, _ in left})
    return results, todo


def require_described(feats: dict[str, FeatureSet], dataset) -> None:
    """Raise when a descriptor described none of the dataset's shapes (nothing to evaluate), naming
    the first reasons; a dataset with no shape at all is not an error here.

    Parameters
    ----------
    feats : dict of str to FeatureSet
        What :func:`compute_features` returned.
    dataset : Dataset
        The dataset described (its size and name).

    Raises
    ------
    SpecdescError
        A feature set without rows for a non-empty dataset; the message gives up to three of the
        distinct ``stage: error`` reasons.

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> from specdesc.features import Failure
    >>> ds = Synthetic(n_classes=1, per_class=2)
    >>> none = FeatureSet("lesi", {}, np.zeros((0, 0)), np.array([]), np.array([]),
    ...                   [Failure(r.name, "lesi", "spectrum", "solver did not converge") for r in ds])
    >>> try:
    ...     require_described({"lesi": none}, ds)
    ... except SpecdescError as e:
    ...     print(e)
    every one of the 2 shapes of synthetic failed for lesi (first reasons: spectrum: solver did not converge)
    """
    for label, fs in feats.items():
        if len(dataset) and fs.n_shapes == 0:
            reasons = "; ".join(sorted({f"{f.stage}: {f.error}" for f in fs.failures})[:3])
            raise SpecdescError(f"every one of the {len(dataset)} shapes of {dataset.name or 'the dataset'} failed for "
                                f"{label} (first reasons: {reasons})")


def check_unique_names(dataset, records) -> None:
    """Refuse a dataset whose records share a name: rows, failures and cached results are matched
    to shapes by name, so two shapes of one name would be mixed up.

    Parameters
    ----------
    dataset : Dataset
        The dataset, for the message.
    records : iterable of ShapeRecord
        Its records.

    Raises
    ------
    SpecdescError
        The first name given twice (with both files, where they have one).

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> ds = Synthetic(n_classes=1, per_class=2)
    >>> check_unique_names(ds, ds.records())  # unique: nothing happens
    >>> try:
    ...     check_unique_names(ds, ds.records() + ds.records()[:1])
    ... except SpecdescError as e:
    ...     print(e)
    two shapes of dataset 'synthetic' are both named 'capsule0': every shape needs a name of its own
    """
    seen: dict[str, Any] = {}
    for r in records:
        if r.name in seen:
            where = f" ({seen[r.name].path} and {r.path})" if r.path or seen[r.name].path else ""
            raise SpecdescError(f"two shapes of dataset {dataset.name or type(dataset).__name__!r} are both named "
                                f"{r.name!r}{where}: every shape needs a name of its own")
        seen[r.name] = r


def _dask_map(dataset, jobs, *, n_jobs, address, plugins=None, **kw):
    """(name, result) of every record, computed on a Dask cluster, in completion order."""
    dist = require("distributed", "dask[distributed]", "compute backend 'dask'")
    Client, LocalCluster, as_completed = dist.Client, dist.LocalCluster, dist.as_completed
    cluster, scratch = None, None
    if address:
        client = Client(address)
    else:
        import tempfile

        import dask

        workers = n_jobs if n_jobs and n_jobs > 0 else None
        scratch = tempfile.TemporaryDirectory(prefix="specdesc-dask-")  # the cluster's spill space, removed after
        with dask.config.set({"temporary-directory": scratch.name}):
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                                   local_directory=scratch.name)
        client = Client(cluster)
    try:
        ds = client.scatter(dataset, broadcast=True)
        futures = [client.submit(_describe_in_worker, ds, r, its, plugins, keys=keys, pure=False, **kw)
                   for r, its, keys in jobs]
        for fut in as_completed(futures):
            yield fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
        if scratch is not None:
            scratch.cleanup()


def _collect(label: str, d: Descriptor, records, results) -> FeatureSet:
    rows, names, labels, fails = [], [], [], []
    for r in records:
        v = results[r.name][label]
        if isinstance(v, Failure):
            fails.append(v if v.descriptor != "*" else Failure(v.name, label, v.stage, v.error))
        else:
            rows.append(v)
            names.append(r.name)
            labels.append(r.label)
    if rows and len({len(x) for x in rows}) > 1:
        raise SpecdescError(f"descriptor {label} returned vectors of different lengths")
    X = np.vstack(rows) if rows else np.zeros((0, 0))
    return FeatureSet(label, d.get_params(), X, np.array(names), np.array(labels), fails)


class _NoBar:
    def update(self, n):
        pass

    def close(self):
        pass


def _logging_beside(bar):
    """Log lines written above the progress bar rather than onto its line."""
    if isinstance(bar, _NoBar):
        return contextlib.nullcontext()
    from tqdm.contrib.logging import logging_redirect_tqdm

    return logging_redirect_tqdm()


def _progress(total: int, show: bool, desc: str):
    if not show:
        return _NoBar()
    try:
        from tqdm.auto import tqdm
    except ImportError:  # pragma: no cover
        return _NoBar()
    return tqdm(total=total, desc=desc, unit="shape", dynamic_ncols=True)
