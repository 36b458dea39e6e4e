"""Descriptors fitted on training shapes: the contract, and the training sample every fit reads.

A :class:`FittedDescriptor` is not a fixed function of one shape: it learns a state (a vocabulary of
geometric words, say) from a set of training shapes, then describes any shape with it. Its life has
three steps, each honest about what it sees:

1. :meth:`~FittedDescriptor.sampler` is a plain descriptor: every training shape's share of the fit, a
   fixed-length vector (``n_samples`` points of the pointwise signature drawn by mass, seeded by the
   shape's masses, so the same shape gives the same points in any dataset and in any order). It goes
   through :func:`specdesc.pipeline.compute_features` like any descriptor: parallel, cached, with its failures reported.
2. :meth:`~FittedDescriptor.fit` reads the samples of the training shapes only, and nothing else
   (:func:`specdesc.fit_descriptor` does steps 1 and 2 on a dataset's chosen shapes).
3. :meth:`~FittedDescriptor.compute` describes a shape with the fitted state, and refuses before a fit.
   The state's digest is part of the descriptor's identity in the feature cache
   (:func:`specdesc.feature_cache.descriptor_identity`), so features of two vocabularies never mix.

Where each experiment fits, and on what, is :mod:`specdesc.evaluation.fitted`'s business: inside each
training fold for the SVM, on another dataset or a held-out split for retrieval, on clean shapes for the
robustness benchmark.
"""

from __future__ import annotations

import copy
import hashlib
import json
import zlib
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ..errors import SpecdescError
from .base import Descriptor, check_positive_int


def _rows(samples, width: int) -> tuple[np.ndarray, list[str] | None]:
    """The pooled training points ``(N, width)`` of ``samples`` (a FeatureSet of sampler rows, a 2-D array of
    such rows, or a sequence of per-shape arrays), and the training shapes' names when a FeatureSet gives them."""
    names = None
    if hasattr(samples, "X") and hasattr(samples, "names"):
        names = [str(n) for n in samples.names]
        samples = samples.X
    if isinstance(samples, np.ndarray) and samples.ndim == 2:
        parts = [samples]
    else:
        parts = [np.asarray(s, dtype=np.float64) for s in samples]
    if not parts or sum(p.size for p in parts) == 0:
        raise SpecdescError("fit needs the samples of at least one training shape, got none")
    rows = []
    for p in parts:
        p = np.asarray(p, dtype=np.float64)
        if p.size % width:
            raise SpecdescError(f"a training sample of {p.size} values is not a whole number of "
                                f"{width}-value points (was it made by this descriptor's sampler()?)")
        rows.append(p.reshape(-1, width))
    pts = np.vstack(rows)
    if not np.isfinite(pts).all():
        raise SpecdescError("the training samples hold non-finite values")
    return pts, names


def canonical_order(points: np.ndarray) -> np.ndarray:
    """``points`` sorted lexicographically by row, so that a fit does not depend on the training shapes' order.

    Parameters
    ----------
    points : (N, m) array_like of float
        Pooled training points.

    Returns
    -------
    (N, m) float64 array
        The same rows, sorted by their first column, ties by the second, and so on.

    Examples
    --------
    >>> canonical_order([[2.0, 0.0], [1.0, 5.0], [1.0, 3.0]]).tolist()
    [[1.0, 3.0], [1.0, 5.0], [2.0, 0.0]]
    """
    p = np.asarray(points, dtype=np.float64)
    return p[np.lexsort(p.T[::-1])]


class FittedDescriptor(Descriptor):
    """Base class of descriptors fitted on training shapes (a vocabulary, a codebook, a projection).

    A subclass declares its parameters as every descriptor does (``seed`` among them), and implements
    :meth:`point_values` (the per-point values the fit and the encoding read), :meth:`fit_state` (the state
    learnt from the pooled training points) and :meth:`encode` (the descriptor of one spectrum under that
    state). The base class gives it :meth:`sampler`, :meth:`fit`, the refusal of :meth:`compute` before a
    fit, the state's digest and its saving and loading.

    Parameters
    ----------
    n_eigs : int
        Nonzero eigenpairs read (each subclass states its default).
    operator : str
        The registered operator read.
    operator_params : dict, optional
        Its parameters.

    Attributes
    ----------
    state_ : dict of str to ndarray or None
        The fitted state (None before :meth:`fit`).
    fitted_on_ : list of str or None
        The training shapes' names, when the fit was given a FeatureSet of samples.

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> from specdesc.descriptors import build_descriptor
    >>> from specdesc import fit_descriptor, describe
    >>> d = build_descriptor("bof", n_words=4, n_samples=50)
    >>> d.is_fitted
    False
    >>> d = fit_descriptor(d, Synthetic(n_classes=2, per_class=2), cache=False)
    >>> d.is_fitted, d.fitted_on_
    (True, ['capsule0', 'capsule1', 'spindle0', 'spindle1'])
    """

    abstract = True
    #: the pipeline, the reports and the contract check know a fitted descriptor by this
    needs_fit: ClassVar[bool] = True

    # --- what a subclass implements -----------------------------------------------------------------
    def n_point_values(self) -> int:
        """Columns of :meth:`point_values` (a subclass says).

        Returns
        -------
        int

        Examples
        --------
        >>> from specdesc.descriptors import BoF
        >>> BoF(signature="wks", n_eigs=100).n_point_values()  # WKS at 8 energies
        8
        """
        raise NotImplementedError

    def point_values(self, spectrum) -> np.ndarray:
        """The per-point values that are sampled, fitted and encoded (a subclass says).

        Parameters
        ----------
        spectrum : Spectrum
            What :meth:`request` asks for.

        Returns
        -------
        (n_points, n_point_values()) float64 array

        Examples
        --------
        See :meth:`specdesc.descriptors.BoF.point_values`.
        """
        raise NotImplementedError

    def fit_state(self, points: np.ndarray) -> dict[str, np.ndarray]:
        """The state learnt from the pooled training points (a subclass says).

        Parameters
        ----------
        points : (N, n_point_values()) float64 array
            Every training shape's sample, pooled, rows in :func:`canonical_order`.

        Returns
        -------
        dict of str to ndarray
            The state, which :meth:`encode` reads as ``self.state_``.

        Examples
        --------
        See :meth:`specdesc.descriptors.BoF.fit_state`.
        """
        raise NotImplementedError

    def encode(self, spectrum) -> np.ndarray:
        """The descriptor of one spectrum under the fitted state ``self.state_`` (a subclass says).

        Parameters
        ----------
        spectrum : Spectrum
            What :meth:`request` asks for.

        Returns
        -------
        (n_features(),) float64 array

        Examples
        --------
        See :meth:`specdesc.descriptors.BoF.encode`.
        """
        raise NotImplementedError

    # --- the contract ---------------------------------------------------------------------------------
    @property
    def state_(self) -> dict[str, np.ndarray] | None:
        """The fitted state, or None before :meth:`fit`."""
        return self.__dict__.get("_state")

    @property
    def fitted_on_(self) -> list[str] | None:
        """The names of the shapes the state was fitted on (None when not known, or before a fit)."""
        return self.__dict__.get("_fitted_on")

    @property
    def is_fitted(self) -> bool:
        """Whether :meth:`fit` (or :meth:`load_state`) has given this descriptor its state."""
        return self.state_ is not None

    def sample_params(self) -> dict[str, Any]:
        """The parameters a training sample depends on (default: all); the sample's cache key reads only these,
        so settings that differ in what the fit makes of the samples (a vocabulary's size) share them.

        Returns
        -------
        dict
            A subset of :meth:`get_params`.

        Examples
        --------
        >>> from specdesc.descriptors import build_descriptor
        >>> "n_words" in build_descriptor("bof").sample_params()
        False
        """
        return self.get_params()

    def sampler(self) -> "TrainingSample":
        """The plain descriptor whose output on a training shape is that shape's share of the fit.

        Returns
        -------
        TrainingSample
            ``n_samples`` points of :meth:`point_values`, drawn with probability proportional to each
            point's mass, flattened to ``n_samples * n_point_values()`` values.

        Examples
        --------
        >>> from specdesc.descriptors import build_descriptor
        >>> s = build_descriptor("bof", n_samples=100).sampler()
        >>> s.n_features(), s.request() == build_descriptor("bof").request()
        (800, True)
        """
        return TrainingSample(self)

    def fit(self, samples, y=None) -> "FittedDescriptor":
        """Learn the state from the training shapes' samples (and from nothing else).

        Parameters
        ----------
        samples : FeatureSet, (n_shapes, n_samples * m) array, or sequence of arrays
            The training shapes' outputs of :meth:`sampler` (a FeatureSet also names the shapes).
        y : array_like, optional
            Accepted for scikit-learn; the fit is unsupervised.

        Returns
        -------
        FittedDescriptor
            This descriptor, fitted (``state_`` and ``fitted_on_`` set).

        Raises
        ------
        SpecdescError
            No samples, non-finite ones, or rows that are not whole points of this descriptor.

        Examples
        --------
        >>> import numpy as np
        >>> from specdesc.descriptors import build_descriptor
        >>> d = build_descriptor("bof", n_words=3, n_samples=10)
        >>> rng = np.random.default_rng(0)
        >>> d.fit([rng.normal(size=(10, 8)), rng.normal(size=(10, 8))]).state_["words"].shape
        (3, 8)
        """
        self.request()
        pts, names = _rows(samples, self.n_point_values())
        state = self.fit_state(canonical_order(pts))
        self.__dict__["_state"] = {k: np.asarray(v) for k, v in state.items()}
        self.__dict__["_fitted_on"] = sorted(names) if names is not None else None
        return self

    def require_fitted(self) -> None:
        """Raise unless the descriptor has been fitted.

        Raises
        ------
        SpecdescError
            Before :meth:`fit`, with the remedy.

        Examples
        --------
        >>> from specdesc import SpecdescError
        >>> from specdesc.descriptors import build_descriptor
        >>> try:
        ...     build_descriptor("bof").require_fitted()
        ... except SpecdescError as exc:
        ...     print(exc)
        bof is fitted on training shapes and has not been: fit it first (specdesc.fit_descriptor(d, dataset), or d.fit(samples))
        """
        if not self.is_fitted:
            raise SpecdescError(f"{self.name or type(self).__name__} is fitted on training shapes and has not been: fit "
                                "it first (specdesc.fit_descriptor(d, dataset), or d.fit(samples))")

    def compute(self, spectrum) -> np.ndarray:
        """:meth:`encode` of ``spectrum`` under the fitted state; refused before a fit.

        Parameters
        ----------
        spectrum : Spectrum
            What :meth:`request` asks for.

        Returns
        -------
        (n_features(),) float64 array

        Raises
        ------
        SpecdescError
            Not fitted yet, or the spectrum is short of what the descriptor reads.

        Examples
        --------
        >>> from specdesc import compute_spectrum, fit_descriptor
        >>> from specdesc.datasets import Synthetic
        >>> from specdesc.descriptors import build_descriptor
        >>> from specdesc.mesh.shapes import blob
        >>> d = fit_descriptor(build_descriptor("bof", n_words=4, n_samples=50), Synthetic(n_classes=2, per_class=1),
        ...                    cache=False)
        >>> s = compute_spectrum(blob(2), d.request().spec, n_nonzero=15, vectors=True, cache=False)
        >>> h = d.compute(s)
        >>> h.shape, round(float(h.sum()), 12)  # a histogram over the 4 words: it sums to 1
        ((4,), 1.0)
        """
        self.require_fitted()
        return self.encode(spectrum)

    def state_digest(self) -> str | None:
        """SHA-256 of the fitted state (None before a fit): what the feature cache keys the outputs by.

        Returns
        -------
        str or None
            64 hex digits over the state's array names, dtypes, shapes and bytes.

        Examples
        --------
        >>> import numpy as np
        >>> from specdesc.descriptors import build_descriptor
        >>> d = build_descriptor("bof", n_words=2, n_samples=4)
        >>> d.state_digest() is None
        True
        >>> len(d.fit([np.arange(32.0).reshape(4, 8)]).state_digest())
        64
        """
        state = self.state_
        if state is None:
            return None
        h = hashlib.sha256()
        for k in sorted(state):
            a = np.ascontiguousarray(state[k])
            h.update(f"{k}:{a.dtype.str}:{a.shape}".encode())
            h.update(a.tobytes())
        return h.hexdigest()

    def unfitted(self) -> "FittedDescriptor":
        """A copy of this descriptor with the same parameters and no state.

        Returns
        -------
        FittedDescriptor

        Examples
        --------
        >>> import numpy as np
        >>> from specdesc.descriptors import build_descriptor
        >>> d = build_descriptor("bof", n_words=2, n_samples=4).fit([np.arange(32.0).reshape(4, 8)])
        >>> d.unfitted().is_fitted, d.unfitted() == d.unfitted()
        (False, True)
        """
        new = copy.copy(self)
        new.__dict__.pop("_state", None)
        new.__dict__.pop("_fitted_on", None)
        new.__dict__.pop("_request", None)
        return new

    def save_state(self, path: str | Path) -> Path:
        """Write the fitted state, the parameters and the training shapes' names to a ``.npz`` file.

        Parameters
        ----------
        path : str or Path
            The file (``.npz`` is added when missing).

        Returns
        -------
        Path
            The file written.

        Raises
        ------
        SpecdescError
            Not fitted yet.

        Examples
        --------
        >>> import numpy as np, tempfile, os
        >>> from specdesc.descriptors import build_descriptor
        >>> d = build_descriptor("bof", n_words=2, n_samples=4).fit([np.arange(32.0).reshape(4, 8)])
        >>> p = d.save_state(os.path.join(tempfile.mkdtemp(), "vocabulary"))
        >>> p.name, build_descriptor("bof", n_words=2, n_samples=4).load_state(p).state_digest() == d.state_digest()
        ('vocabulary.npz', True)
        """
        self.require_fitted()
        p = Path(path)
        if p.suffix != ".npz":
            p = p.with_name(p.name + ".npz")
        p.parent.mkdir(parents=True, exist_ok=True)
        meta = {"descriptor": self.name, "params": self.get_params(), "fitted_on": self.fitted_on_,
                "digest": self.state_digest()}
        np.savez_compressed(p, __meta__=np.array(json.dumps(meta, default=repr)),
                            **{f"state_{k}": v for k, v in self.state_.items()})
        return p

    def load_state(self, path: str | Path) -> "FittedDescriptor":
        """Give this descriptor the state saved by :meth:`save_state` (of a descriptor of the same parameters).

        Parameters
        ----------
        path : str or Path
            A file :meth:`save_state` wrote.

        Returns
        -------
        FittedDescriptor
            This descriptor, fitted.

        Raises
        ------
        SpecdescError
            The file is not such a state, or was saved by a descriptor of other parameters (named).

        Examples
        --------
        See :meth:`save_state`.
        """
        p = Path(path)
        try:
            with np.load(p, allow_pickle=False) as z:
                meta = json.loads(str(z["__meta__"]))
                state = {k[len("state_"):]: z[k] for k in z.files if k.startswith("state_")}
        except (OSError, KeyError, ValueError) as exc:
            raise SpecdescError(f"not a fitted state: {exc}", str(p)) from None
        mine = json.loads(json.dumps({"descriptor": self.name, "params": self.get_params()}, default=repr))
        theirs = {"descriptor": meta.get("descriptor"), "params": meta.get("params")}
        if mine != theirs:
            raise SpecdescError(f"saved by {theirs['descriptor']} with {theirs['params']}, not by this "
                                f"{mine['descriptor']} with {mine['params']}", str(p))
        self.__dict__["_state"] = state
        self.__dict__["_fitted_on"] = meta.get("fitted_on")
        return self

    def set_params(self, **params) -> "FittedDescriptor":
        """Set parameters (see :meth:`Descriptor.set_params`); a change forgets the fitted state, which was
        learnt under the old ones.

        Parameters
        ----------
        **params
            Parameter name -> new value.

        Returns
        -------
        FittedDescriptor
            This descriptor; unfitted when a value changed.

        Examples
        --------
        >>> import numpy as np
        >>> from specdesc.descriptors import build_descriptor
        >>> d = build_descriptor("bof", n_words=2, n_samples=4).fit([np.arange(32.0).reshape(4, 8)])
        >>> d.set_params(n_words=2).is_fitted, d.set_params(n_words=3).is_fitted
        (True, False)
        """
        before = self.get_params()
        super().set_params(**params)
        if self.get_params() != before:
            self.__dict__.pop("_state", None)
            self.__dict__.pop("_fitted_on", None)
        return self

    def __eq__(self, other) -> bool:
        return super().__eq__(other) and self.state_digest() == other.state_digest()

    def __hash__(self) -> int:
        return hash((super().__hash__(), self.state_digest()))


class TrainingSample(Descriptor):
    """A fitted descriptor's training sample of one shape: ``n_samples`` of its points, drawn by mass.

    The draw's generator is seeded by the descriptor's ``seed`` and the CRC-32 of the shape's masses (fixed
    by the shape alone, where the eigenvectors' last bits depend on how the spectrum was solved), so that a
    shape gives the same points wherever it is and whichever shapes are beside it (the fit is then the same
    for the same training shapes in any order). Not registered: it is reached
    through :meth:`FittedDescriptor.sampler`.

    Parameters
    ----------
    owner : FittedDescriptor
        The descriptor whose :meth:`~FittedDescriptor.point_values` are sampled; its ``n_samples`` and
        ``seed`` parameters say how many and from which seed.

    Examples
    --------
    >>> from specdesc import compute_spectrum
    >>> from specdesc.descriptors import build_descriptor
    >>> from specdesc.mesh.shapes import blob
    >>> s = build_descriptor("bof", n_samples=20).sampler()
    >>> spec = compute_spectrum(blob(2), s.request().spec, n_nonzero=15, vectors=True, cache=False)
    >>> x = s(spec)
    >>> x.shape, bool((x == s(spec)).all())
    ((160,), True)
    """

    abstract = True
    needs_vectors = True

    def __init__(self, owner: "FittedDescriptor"):
        self.owner = owner.unfitted()
        self.n_eigs = owner.n_eigs
        self.operator = owner.operator
        self.operator_params = owner.operator_params
        self.name = f"{owner.name or type(owner).__name__}.sample"
        self.needs_vectors = owner.needs_vectors

    def get_params(self) -> dict[str, Any]:
        """The owner's name and the parameters its sample depends on (:meth:`FittedDescriptor.sample_params`).

        Returns
        -------
        dict
            ``owner`` (its registry name) and ``params``.

        Examples
        --------
        >>> from specdesc.descriptors import build_descriptor
        >>> sorted(build_descriptor("bof").sampler().get_params())
        ['owner', 'params']
        """
        return {"owner": self.owner.name, "params": self.owner.sample_params()}

    def _make_request(self):
        return self.owner.request()

    def n_eigs_required(self) -> int:
        """The owner's (see :meth:`Descriptor.n_eigs_required`).

        Returns
        -------
        int

        Examples
        --------
        >>> from specdesc.descriptors import build_descriptor
        >>> build_descriptor("bof", n_eigs=20).sampler().n_eigs_required()
        20
        """
        return self.owner.n_eigs_required()

    def n_features(self) -> int:
        """``n_samples * n_point_values()`` of the owner.

        Returns
        -------
        int

        Examples
        --------
        >>> from specdesc.descriptors import build_descriptor
        >>> build_descriptor("bof", n_samples=10).sampler().n_features()
        80
        """
        return int(self.owner.n_samples) * int(self.owner.n_point_values())

    def compute(self, spectrum) -> np.ndarray:
        """The sample: ``n_samples`` points drawn with replacement, probability proportional to mass.

        Parameters
        ----------
        spectrum : Spectrum
            What the owner reads.

        Returns
        -------
        (n_features(),) float64 array
            The drawn points' values, point-major.

        Examples
        --------
        See the class.
        """
        values = np.asarray(self.owner.point_values(spectrum), dtype=np.float64)
        w = np.asarray(spectrum.mass, dtype=np.float64)
        if len(w) != len(values) or not (w.sum() > 0):
            raise SpecdescError("the training sample needs a positive mass at every point", spectrum.source)
        # seeded by the masses, which the shape alone fixes (the eigenvectors' last bits depend on the solve)
        seed = zlib.crc32(np.ascontiguousarray(w).tobytes())
        rng = np.random.default_rng([int(self.owner.seed), seed, len(values)])
        idx = rng.choice(len(values), size=int(self.owner.n_samples), replace=True, p=w / w.sum())
        return values[idx].ravel()

    def __repr__(self) -> str:
        return f"TrainingSample({self.owner!r})"


def check_fit_params(d: FittedDescriptor) -> None:
    """The parameters every fitted descriptor of this package shares: ``n_samples >= 1``, an integer ``seed``."""
    check_positive_int(d, "n_samples")
    if isinstance(d.seed, bool) or not isinstance(d.seed, (int, np.integer)) or d.seed < 0:
        raise SpecdescError(f"{type(d).__name__}: seed must be an integer >= 0, got {d.seed!r}")


__all__ = ["FittedDescriptor", "TrainingSample", "canonical_order"]
