"""Fitted descriptors' features for cross-validation: fitted anew on each training fold, on it alone.

:class:`FoldFeatures` is a fitted descriptor's (:class:`~specdesc.descriptors.fitted.FittedDescriptor`:
a vocabulary of geometric words, say) features over a dataset, made for a given set of training rows:
``F(train)`` is every shape described by the descriptor fitted on ``train`` alone. The evaluation's
cross-validations (:func:`~specdesc.evaluation.cross_validate`, :func:`~specdesc.evaluation.paired_ttest`,
:func:`~specdesc.evaluation.classify`, :func:`~specdesc.evaluation.compare`,
:func:`~specdesc.evaluation.tuning.nested_cv`) take it in place of a matrix. It sits beside the pipeline
because it runs it: one pass of :func:`~specdesc.pipeline.compute_features` per set of folds
(:func:`prepare_together`).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from .errors import SpecdescError


class FoldFeatures:
    """A fitted descriptor's features over a dataset, fitted on a given training set each time they are read.

    ``F(train)`` is the ``(n_shapes, d)`` matrix of every shape described by the descriptor fitted on the
    training shapes ``train`` (row indices) alone: a test fold is encoded with the vocabulary of its
    training fold, never one that saw it. :meth:`prepare` fits every training set of a cross-validation at
    once and encodes the shapes for all of them in one pass of :func:`~specdesc.pipeline.compute_features`
    (the spectra are read once per shape, and each shape's pointwise signature once per spectrum).

    Parameters
    ----------
    descriptor : str or FittedDescriptor
        The fitted descriptor (its parameters; any state it holds is not used).
    dataset : Dataset
        The shapes.
    samples : FeatureSet, optional
        The shapes' training samples (``descriptor.sampler()``'s features); computed here when not given.
        Its shapes, in its order, are the rows.
    **kw
        Passed on to :func:`~specdesc.pipeline.compute_features` (``n_jobs``, ``cache``, ...).

    Attributes
    ----------
    names, labels : (n,) str arrays
        The rows' shapes and classes.
    fits : list of list of str
        The training shapes of every fit made so far (in the order made), for audits.

    Examples
    --------
    >>> import numpy as np
    >>> from specdesc.datasets import Synthetic
    >>> from specdesc.evaluation import cross_validate
    >>> ds = Synthetic(n_classes=2, per_class=4)
    >>> F = FoldFeatures("bof", ds, cache=False, feature_cache=False, n_words=4, n_samples=50)
    >>> F.names.tolist()[:3], F(np.arange(4)).shape
    (['capsule0', 'capsule1', 'capsule2'], (8, 4))
    >>> F.fits[-1]
    ['capsule0', 'capsule1', 'capsule2', 'capsule3']
    >>> r = cross_validate(F, F.labels, n_splits=2, n_repeats=1)
    >>> len(F.fits), r["accuracy_mean"]  # one more fit per training fold
    (3, 1.0)
    """

    def __init__(self, descriptor, dataset, *, samples=None, **kw):
        from .descriptors.base import build_descriptor
        from .pipeline import compute_features

        params = {k: kw.pop(k) for k in list(kw) if k not in _COMPUTE_KW}
        d = build_descriptor(descriptor, **params)
        if not getattr(d, "needs_fit", False):
            raise SpecdescError(f"{d.name or type(d).__name__} is not a fitted descriptor: use its feature matrix")
        self.descriptor = d.unfitted()
        self.dataset = dataset
        self.kw = kw
        if samples is None:
            samples = compute_features(dataset, {"sample": self.descriptor.sampler()}, **kw)["sample"]
        if samples.n_shapes == 0:
            raise SpecdescError(f"{self.descriptor.name}: no shape of {dataset.name or 'the dataset'} could be sampled")
        self.samples = samples
        self.names = np.asarray(samples.names)
        self.labels = np.asarray(samples.labels)
        self.failures = list(samples.failures)
        self.fits: list[list[str]] = []
        self._X: dict[tuple[str, ...], np.ndarray] = {}

    def __len__(self) -> int:
        return len(self.names)

    def _key(self, train) -> tuple[str, ...]:
        idx = np.asarray(train)
        if idx.dtype == bool:
            idx = np.flatnonzero(idx)
        if idx.size == 0:
            raise SpecdescError("a fit needs at least one training shape")
        return tuple(sorted(str(n) for n in self.names[idx]))

    def fitted(self, train):
        """The descriptor fitted on the training rows ``train`` only.

        Parameters
        ----------
        train : array_like of int or bool
            Row indices (or a mask) of the training shapes.

        Returns
        -------
        FittedDescriptor
            A new fitted copy.

        Examples
        --------
        See the class.
        """
        key = self._key(train)
        self.fits.append(list(key))
        return self.descriptor.unfitted().fit(self.samples.subset(list(key)))

    def prepare(self, trains: Sequence) -> None:
        """Fit the descriptor on each training set not fitted yet, and encode every shape for each, in one pass.

        Parameters
        ----------
        trains : sequence of array_like
            Training row indices (or masks), one per fold.

        Raises
        ------
        SpecdescError
            A shape that could be sampled but not encoded (named).

        Examples
        --------
        See the class.
        """
        prepare_together([self], trains)

    def _todo(self, trains) -> dict:
        todo: dict[tuple[str, ...], object] = {}
        for tr in trains:
            key = self._key(tr)
            if key not in self._X and key not in todo:
                todo[key] = self.fitted(tr)
        return todo

    def __call__(self, train) -> np.ndarray:
        """The features of every row under the descriptor fitted on the rows ``train``.

        Parameters
        ----------
        train : array_like of int or bool
            The training rows.

        Returns
        -------
        (len(self), n_features) float64 array
            Rows in :attr:`names` order.

        Examples
        --------
        See the class.
        """
        key = self._key(train)
        if key not in self._X:
            self.prepare([train])
        return self._X[key]

    def restricted(self, names) -> "FoldFeatures":
        """The same features over the shapes ``names`` only, in that order (for a comparison on shared shapes).

        Parameters
        ----------
        names : iterable of str
            Shapes among :attr:`names`.

        Returns
        -------
        FoldFeatures
            This one when ``names`` are its rows in its order (its fits are kept); else a new one, nothing
            fitted yet, whose folds are fitted on its own rows.

        Examples
        --------
        >>> from specdesc.datasets import Synthetic
        >>> F = FoldFeatures("bof", Synthetic(n_classes=2, per_class=2), cache=False, n_samples=40)
        >>> F.restricted(["spindle1", "capsule0"]).names.tolist()
        ['spindle1', 'capsule0']
        """
        names = [str(n) for n in names]
        if names == [str(n) for n in self.names]:
            return self  # the same rows: its fits are shared
        return FoldFeatures(self.descriptor, self.dataset, samples=self.samples.subset(names), **self.kw)

    def __repr__(self) -> str:
        return f"FoldFeatures({self.descriptor!r}, {len(self)} shapes, {len(self._X)} fits)"


def fold_features(descriptors, dataset, **kw) -> dict:
    """:class:`FoldFeatures` of several fitted descriptors over one dataset, their training samples computed in
    one pass (each shape loaded once for all of them).

    Parameters
    ----------
    descriptors : mapping of str to (str or FittedDescriptor)
        Label -> a fitted descriptor (its parameters; any state it holds is not used).
    dataset : Dataset
        The shapes.
    **kw
        Passed on to :func:`~specdesc.pipeline.compute_features` (``n_jobs``, ``cache``, ...).

    Returns
    -------
    dict of str to FoldFeatures
        Label -> its fold features, in the order given.

    Raises
    ------
    SpecdescError
        A descriptor that is not a fitted one, or one of whose samples none could be computed.

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> F = fold_features({"bag": "bof", "pairs": "ssbof"}, Synthetic(n_classes=2, per_class=2), cache=False)
    >>> F["bag"].names.tolist() == F["pairs"].names.tolist(), len(F["pairs"])
    (True, 4)
    """
    from .descriptors.base import build_descriptor
    from .pipeline import compute_features

    built = {label: build_descriptor(d) for label, d in descriptors.items()}
    for d in built.values():
        if not getattr(d, "needs_fit", False):
            raise SpecdescError(f"{d.name or type(d).__name__} is not a fitted descriptor: use its feature matrix")
    samples = compute_features(dataset, {label: d.unfitted().sampler() for label, d in built.items()}, **kw)
    return {label: FoldFeatures(d, dataset, samples=samples[label], **kw) for label, d in built.items()}


def prepare_together(features: Sequence[FoldFeatures], trains: Sequence) -> None:
    """:meth:`FoldFeatures.prepare` of several fitted descriptors' features over one dataset, in one pass:
    each shape is loaded once for all of them and all their folds.

    Parameters
    ----------
    features : sequence of FoldFeatures
        Over the same dataset and compute settings (the first one's are used), with the same rows.
    trains : sequence of array_like
        Training row indices (or masks), one per fold.

    Raises
    ------
    SpecdescError
        Features of different rows, or a shape that could be sampled but not encoded (named).

    Examples
    --------
    >>> import numpy as np
    >>> from specdesc.datasets import Synthetic
    >>> ds = Synthetic(n_classes=2, per_class=2)
    >>> a = FoldFeatures("bof", ds, cache=False, n_words=3, n_samples=30)
    >>> b = FoldFeatures("ssbof", ds, cache=False, n_words=3, n_samples=30)
    >>> prepare_together([a, b], [np.array([0, 2]), np.array([1, 3])])
    >>> len(a.fits), len(b.fits), b(np.array([0, 2])).shape
    (2, 2, (4, 6))
    """
    from .pipeline import compute_features

    features = list(features)
    if not features:
        return
    first = features[0]
    if any(list(F.names) != list(first.names) for F in features):
        raise SpecdescError("fold features prepared together must hold the same shapes in the same order")
    labels, where = {}, {}
    for i, F in enumerate(features):
        for j, (key, d) in enumerate(F._todo(trains).items()):
            labels[f"{i}:fold{j}"] = d
            where[f"{i}:fold{j}"] = (F, key)
    if not labels:
        return
    # per-fold encodings are not kept in the feature cache (thousands of entries no later run reads: a tuning
    # grid's 15 fitted settings over 30 folds wrote 450 files per shape); the spectra still come from theirs
    feats = compute_features(first.dataset.select(first.names), labels,
                             **{**first.kw, "progress": False, "feature_cache": False})
    for label, (F, key) in where.items():
        fs = feats[label]
        if fs.failures:
            f = fs.failures[0]
            raise SpecdescError(f"{F.descriptor.name}: shape {f.name} was sampled but not encoded "
                                f"({f.stage}): {f.error}")
        F._X[key] = fs.subset(list(F.names)).X


#: compute_features' keywords: every other keyword of FoldFeatures is a descriptor parameter
_COMPUTE_KW = ("n_jobs", "cache", "check", "progress", "prefetch", "backend", "address", "feature_cache",
               "keep_vectors")


__all__ = ["FoldFeatures", "fold_features", "prepare_together"]
