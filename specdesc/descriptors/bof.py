"""ShapeGoogle's bags of geometric words (Bronstein, Bronstein, Guibas, Ovsjanikov 2011).

Every point's pointwise signature (HKS by default, WKS or SI-HKS) is a "geometric feature"; a vocabulary
of ``n_words`` words is learnt from the features of training shapes by k-means; each point is then
soft-quantized into the words, and a shape is described by

* its **bag of features** (BoF, ``bof``): the mass-weighted mean of its points' word distributions,
  a histogram over the words that sums to 1;
* its **spatially-sensitive bag** (SS-BoF, ``ssbof``): the words' co-occurrence under the heat kernel
  at time ``t``, ``F = Theta^T A K_t A Theta`` (``Theta`` the points' word distributions, ``A`` the mass),
  from the eigenpairs already computed.

Both are fitted descriptors (:class:`~specdesc.descriptors.fitted.FittedDescriptor`): they refuse to describe
a shape before their vocabulary is fitted, and are fitted only where an experiment allows it.
"""

from __future__ import annotations

import hashlib
import weakref
from collections.abc import Mapping
from typing import Literal

import numpy as np

from ..errors import SpecdescError
from .base import build_descriptor, check_positive_int, register_descriptor
from .fitted import FittedDescriptor, canonical_order, check_fit_params
from .kernels import scale_free_eigenvalues

#: the pointwise signatures a bag can quantize
SIGNATURES = ("hks", "wks", "sihks")

#: spectrum -> {signature's repr: its pointwise values}: the bags of one shape (one per fold's vocabulary in a
#: cross-validation) read one signature
_POINTWISE: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


#: (training points' digest, shape, n_words, seed) -> the k-means words, the 64 latest
_WORDS: dict = {}


def soft_assign(z: np.ndarray, words: np.ndarray, sigma: float) -> np.ndarray:
    """Each point's distribution over the words: ``exp(-|z - w|^2 / (2 sigma^2))``, normalized per point.

    Parameters
    ----------
    z : (n, m) array_like of float
        The points (standardized features).
    words : (V, m) array_like of float
        The vocabulary.
    sigma : float
        The width of the Gaussian, > 0.

    Returns
    -------
    (n, V) float64 array
        Rows sum to 1 (computed by the log-sum-exp, so that a point far from every word is still assigned).

    Examples
    --------
    >>> import numpy as np
    >>> theta = soft_assign([[0.0], [1.0], [0.5]], [[0.0], [1.0]], sigma=0.25)
    >>> theta.round(3).tolist()
    [[1.0, 0.0], [0.0, 1.0], [0.5, 0.5]]
    """
    z = np.asarray(z, dtype=np.float64)
    w = np.asarray(words, dtype=np.float64)
    d2 = (z**2).sum(1)[:, None] - 2.0 * z @ w.T + (w**2).sum(1)[None, :]
    logits = -np.maximum(d2, 0.0) / (2.0 * float(sigma) ** 2)
    logits -= logits.max(axis=1, keepdims=True)
    theta = np.exp(logits)
    theta /= theta.sum(axis=1, keepdims=True)
    return theta


def word_spacing(words: np.ndarray) -> float:
    """The median distance from each word to its nearest other word.

    Parameters
    ----------
    words : (V, m) array_like of float
        At least two words.

    Returns
    -------
    float

    Examples
    --------
    >>> word_spacing([[0.0], [1.0], [3.0]])  # nearest distances 1, 1, 2
    1.0
    """
    w = np.asarray(words, dtype=np.float64)
    d = np.sqrt(np.maximum((w**2).sum(1)[:, None] - 2.0 * w @ w.T + (w**2).sum(1)[None, :], 0.0))
    np.fill_diagonal(d, np.inf)
    return float(np.median(d.min(axis=1)))


@register_descriptor("bof")
class BoF(FittedDescriptor):
    """Bag of geometric words: the histogram of a shape's points over a vocabulary learnt from training shapes.

    Every point's ``signature`` (HKS by default: its ``pointwise`` values at the signature's time or energy
    grid) is standardized by the training points' mean and standard deviation per column and
    soft-quantized into the ``n_words`` words of a k-means vocabulary (scikit-learn's ``KMeans``, k-means++ seeded,
    on ``n_samples`` points per training shape drawn by mass): point ``x`` belongs to word ``w`` with weight
    ``exp(-|z(x) - w|^2 / (2 sigma^2))``, normalized over the words, ``sigma = width`` times the median
    distance between nearest words. The descriptor is the mass-weighted mean of the points' weights: an
    L1-normalized histogram of ``n_words`` values, unchanged by a scaling (the signature is
    area-normalized) and by a renumbering of the vertices.

    Parameters
    ----------
    n_eigs : int, default 15
        Nonzero eigenpairs the signature reads (HKS's default; WKS and SI-HKS want 100, their defaults).
    signature : {"hks", "wks", "sihks"}, default "hks"
        The pointwise signature quantized.
    signature_params : dict, optional
        Its other parameters (``{"n_times": 6}``; not ``n_eigs`` or ``operator``, which are the bag's).
    n_words : int, default 48
        The vocabulary's size (ShapeGoogle used vocabularies of a few dozen words; 48 is ours).
    width : float, default 1.0
        The soft quantization's width, relative to the vocabulary's spacing.
    n_samples : int, default 200
        Points drawn from each training shape for the k-means (200 from each of 360 shapes make a fit of
        0.6 s).
    seed : int, default 0
        Seeds the draw and the k-means: the same training shapes give the same vocabulary.
    operator : str, default "cotangent"
    operator_params : dict, optional

    References
    ----------
    Bronstein, A. M., Bronstein, M. M., Guibas, L. J., Ovsjanikov, M. "Shape Google: geometric words and
    expressions for invariant shape retrieval." ACM Transactions on Graphics 30(1), 1:1-1:20 (2011).

    Examples
    --------
    >>> from specdesc import describe, fit_descriptor
    >>> from specdesc.datasets import Synthetic
    >>> from specdesc.mesh.shapes import blob
    >>> d = fit_descriptor(BoF(n_words=8, n_samples=100), Synthetic(n_classes=2, per_class=2), cache=False)
    >>> h = describe(blob(2), d, cache=False)
    >>> h.shape, round(float(h.sum()), 12), bool((h >= 0).all())
    ((8,), 1.0, True)
    """

    label = "BoF"
    reference = "Bronstein et al. 2011 (ShapeGoogle)"
    needs_vectors = True
    search_space = {"n_words": [16, 48, 96], "width": [0.5, 1.0, 2.0]}

    n_eigs: int = 15
    signature: Literal["hks", "wks", "sihks"] = "hks"
    signature_params: dict | None = None
    n_words: int = 48
    width: float = 1.0
    n_samples: int = 200
    seed: int = 0

    def check_params(self) -> None:
        """Refuse a vocabulary under 2 words, a width that is not positive, bad sampling parameters, and
        signature parameters that the signature refuses or that are the bag's own.

        Raises
        ------
        SpecdescError
            Naming the parameter.

        Examples
        --------
        >>> from specdesc import SpecdescError
        >>> try:
        ...     BoF(signature_params={"n_eigs": 5})
        ... except SpecdescError as exc:
        ...     print(exc)
        BoF: signature_params may not set n_eigs, operator or operator_params (they are the bag's own), got ['n_eigs']
        """
        check_positive_int(self, "n_words", 2)
        check_fit_params(self)
        if not (isinstance(self.width, (int, float)) and not isinstance(self.width, bool) and self.width > 0):
            raise SpecdescError(f"{type(self).__name__}: width must be a number > 0, got {self.width!r}")
        sp = self.signature_params
        if sp is not None and not isinstance(sp, Mapping):
            raise SpecdescError(f"{type(self).__name__}: signature_params must be a mapping, got {sp!r}")
        own = sorted(set(sp or {}) & {"n_eigs", "operator", "operator_params"})
        if own:
            raise SpecdescError(f"{type(self).__name__}: signature_params may not set n_eigs, operator or "
                                f"operator_params (they are the bag's own), got {own}")
        self.point_signature()

    def sample_params(self) -> dict:
        """Every parameter but those the k-means and the quantization read (``n_words``, ``width``, ``time``).

        Returns
        -------
        dict

        Examples
        --------
        >>> sorted(SSBoF().sample_params())
        ['n_eigs', 'n_samples', 'operator', 'operator_params', 'seed', 'signature', 'signature_params']
        """
        return {k: v for k, v in self.get_params().items() if k not in ("n_words", "width", "time")}

    def point_signature(self):
        """The pointwise signature quantized, built with the bag's eigenpairs and operator.

        Returns
        -------
        PointSignature

        Examples
        --------
        >>> BoF(signature="wks", n_eigs=100).point_signature()
        WKS(n_eigs=100, n_energies=8, e_min=1.5, e_max=7.0, sigma=0.8, quantiles=(0.1, 0.25, 0.5, 0.75, 0.9), log=False, operator='cotangent', operator_params=None)
        """
        key = repr(self.get_params())
        memo = self.__dict__.get("_signature")
        if memo is None or memo[0] != key:  # built (and checked) once per set of parameters: every encoding reads it
            memo = (key, build_descriptor(self.signature, n_eigs=self.n_eigs, operator=self.operator,
                                          operator_params=self.operator_params, **dict(self.signature_params or {})))
            self.__dict__["_signature"] = memo
        return memo[1]

    def n_point_values(self) -> int:
        """The signature's columns per point.

        Returns
        -------
        int

        Examples
        --------
        >>> BoF().n_point_values()  # HKS at 8 times
        8
        """
        return int(self.point_signature().n_values())

    def n_features(self) -> int:
        """``n_words``: one histogram bin per word.

        Returns
        -------
        int

        Examples
        --------
        >>> BoF(n_words=16).n_features()
        16
        """
        return int(self.n_words)

    def point_values(self, spectrum) -> np.ndarray:
        """The signature at every point (computed once per spectrum for every bag of the same signature).

        Parameters
        ----------
        spectrum : Spectrum
            With the eigenpairs the signature reads.

        Returns
        -------
        (n_points, n_point_values()) float64 array
            Read-only.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import blob
        >>> d = BoF()
        >>> s = compute_spectrum(blob(2), d.request().spec, n_nonzero=15, vectors=True, cache=False)
        >>> d.point_values(s).shape
        (162, 8)
        """
        sig = self.point_signature()
        key = repr(sig)
        try:
            memo = _POINTWISE.setdefault(spectrum, {})
        except TypeError:
            memo = {}
        if key not in memo:
            v = np.asarray(sig.pointwise(spectrum), dtype=np.float64)
            v.setflags(write=False)
            memo[key] = v
        return memo[key]

    def fit_state(self, points: np.ndarray) -> dict[str, np.ndarray]:
        """The vocabulary of the pooled training points: standardization, k-means words, soft width.

        Parameters
        ----------
        points : (N, n_point_values()) float64 array
            The training shapes' samples, pooled, in canonical order.

        Returns
        -------
        dict
            ``mean`` and ``scale`` (per column), ``words`` (``(n_words, m)`` in canonical order, standardized)
            and ``sigma``.

        Raises
        ------
        SpecdescError
            Fewer distinct training points than words.

        Examples
        --------
        >>> import numpy as np
        >>> pts = np.vstack([np.zeros((5, 8)), np.ones((5, 8))])
        >>> st = BoF(n_words=2).fit_state(pts)
        >>> st["words"][:, 0].tolist(), round(float(st["sigma"]), 4)  # the two words are 2 sqrt(8) apart
        ([-1.0, 1.0], 5.6569)
        """
        from sklearn.cluster import KMeans

        n_distinct = len(np.unique(points, axis=0))
        if n_distinct < self.n_words:
            raise SpecdescError(f"{type(self).__name__}: {n_distinct} distinct training points cannot make "
                                f"{self.n_words} words: fit on more shapes or with more n_samples")
        mean = points.mean(axis=0)
        scale = points.std(axis=0)
        scale = np.where(scale > 0, scale, 1.0)
        z = (points - mean) / scale
        key = (hashlib.sha256(np.ascontiguousarray(z).tobytes()).hexdigest(), z.shape, int(self.n_words), int(self.seed))
        words = _WORDS.get(key)
        if words is None:  # settings that differ in width or time share the k-means of their training points
            km = KMeans(n_clusters=int(self.n_words), n_init=1, random_state=int(self.seed)).fit(z)
            words = canonical_order(km.cluster_centers_)
            if len(_WORDS) >= 64:
                _WORDS.pop(next(iter(_WORDS)))
            _WORDS[key] = words
        words = words.copy()
        sigma = float(self.width) * word_spacing(words)
        return {"mean": mean, "scale": scale, "words": words, "sigma": np.array(sigma)}

    def word_weights(self, spectrum) -> np.ndarray:
        """Each point's distribution over the fitted words.

        Parameters
        ----------
        spectrum : Spectrum
            What the bag reads.

        Returns
        -------
        (n_points, n_words) float64 array
            Rows sum to 1.

        Raises
        ------
        SpecdescError
            Not fitted yet.

        Examples
        --------
        See :meth:`encode`.
        """
        self.require_fitted()
        st = self.state_
        z = (self.point_values(spectrum) - st["mean"]) / st["scale"]
        return soft_assign(z, st["words"], float(st["sigma"]))

    def encode(self, spectrum) -> np.ndarray:
        """The bag: the mass-weighted mean of the points' word distributions.

        Parameters
        ----------
        spectrum : Spectrum
            What the bag reads.

        Returns
        -------
        (n_words,) float64 array
            Nonnegative, sums to 1.

        Examples
        --------
        >>> import numpy as np
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import blob
        >>> s = compute_spectrum(blob(2), BoF().request().spec, n_nonzero=15, vectors=True, cache=False)
        >>> d = BoF(n_words=4, n_samples=200).fit([BoF(n_samples=200).sampler()(s)])
        >>> bool(np.allclose(d.encode(s), s.mass @ d.word_weights(s) / s.mass.sum()))
        True
        """
        theta = self.word_weights(spectrum)
        m = np.asarray(spectrum.mass, dtype=np.float64)
        return (m @ theta) / m.sum()


@register_descriptor("ssbof")
class SSBoF(BoF):
    """Spatially-sensitive bag of words: the words' co-occurrence under the heat kernel at one time.

    With ``Theta`` the points' word distributions (as :class:`BoF` quantizes them) and ``K_t`` the heat
    kernel of the area-normalized shape, ``F = Theta^T A K_t A Theta`` (ShapeGoogle's eq. 6) is a
    symmetric ``n_words x n_words`` matrix: how much heat flows in time ``t`` between the points of word
    ``v`` and those of word ``w``. From the eigenpairs, with ``a`` the masses over the total and
    ``phi_i`` the eigenvectors scaled to a unit mean square,
    ``F = h h^T + sum_i exp(-t l_i A) p_i p_i^T`` where ``h = Theta^T a`` is the bag and
    ``p_i = Theta^T (a * phi_i)``: since every ``phi_i`` is orthogonal to the constants, ``F`` sums to 1
    exactly. The descriptor is its upper triangle with the off-diagonal entries doubled,
    ``n_words (n_words + 1) / 2`` values that sum to 1.

    Parameters
    ----------
    n_eigs : int, default 15
    signature : {"hks", "wks", "sihks"}, default "hks"
    signature_params : dict, optional
    n_words : int, default 16
        Smaller than the bag's: the descriptor grows as its square.
    width : float, default 1.0
    time : float, default 0.05
        The heat kernel's time on the unit-area shape (HKS's grid runs from 0.01 to 1).
    n_samples : int, default 200
    seed : int, default 0
    operator : str, default "cotangent"
    operator_params : dict, optional

    References
    ----------
    Bronstein, A. M., Bronstein, M. M., Guibas, L. J., Ovsjanikov, M. "Shape Google: geometric words and
    expressions for invariant shape retrieval." ACM Transactions on Graphics 30(1), 1:1-1:20 (2011).

    Examples
    --------
    >>> from specdesc import describe, fit_descriptor
    >>> from specdesc.datasets import Synthetic
    >>> from specdesc.mesh.shapes import blob
    >>> d = fit_descriptor(SSBoF(n_words=4, n_samples=100), Synthetic(n_classes=2, per_class=2), cache=False)
    >>> x = describe(blob(2), d, cache=False)
    >>> x.shape, round(float(x.sum()), 10)  # 4 * 5 / 2 co-occurrences
    ((10,), 1.0)
    """

    label = "SS-BoF"
    search_space = {"n_words": [8, 16], "time": [0.02, 0.05, 0.2]}

    n_eigs: int = 15
    signature: Literal["hks", "wks", "sihks"] = "hks"
    signature_params: dict | None = None
    n_words: int = 16
    width: float = 1.0
    time: float = 0.05
    n_samples: int = 200
    seed: int = 0

    def check_params(self) -> None:
        """As :meth:`BoF.check_params`, and a positive ``time``.

        Raises
        ------
        SpecdescError
            Naming the parameter.

        Examples
        --------
        >>> from specdesc import SpecdescError
        >>> try:
        ...     SSBoF(time=0)
        ... except SpecdescError as exc:
        ...     print(exc)
        SSBoF: time must be a number > 0, got 0
        """
        if not (isinstance(self.time, (int, float)) and not isinstance(self.time, bool) and self.time > 0):
            raise SpecdescError(f"{type(self).__name__}: time must be a number > 0, got {self.time!r}")
        super().check_params()

    def n_features(self) -> int:
        """``n_words (n_words + 1) / 2``: the co-occurrence matrix's upper triangle.

        Returns
        -------
        int

        Examples
        --------
        >>> SSBoF(n_words=16).n_features()
        136
        """
        v = int(self.n_words)
        return v * (v + 1) // 2

    def cooccurrence(self, spectrum) -> np.ndarray:
        """The ``n_words x n_words`` matrix ``F = Theta^T A K_t A Theta`` of the area-normalized shape.

        Parameters
        ----------
        spectrum : Spectrum
            With ``n_eigs`` nonzero eigenpairs, eigenvectors included.

        Returns
        -------
        (n_words, n_words) float64 array
            Symmetric; its entries sum to 1.

        Raises
        ------
        SpecdescError
            Not fitted yet, or too few eigenpairs.

        Examples
        --------
        >>> import numpy as np
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import blob
        >>> s = compute_spectrum(blob(2), SSBoF().request().spec, n_nonzero=15, vectors=True, cache=False)
        >>> d = SSBoF(n_words=3, n_samples=200).fit([SSBoF(n_samples=200).sampler()(s)])
        >>> F = d.cooccurrence(s)
        >>> bool(np.allclose(F, F.T)), round(float(F.sum()), 10)
        (True, 1.0)
        >>> bool(np.allclose(F.sum(axis=1), BoF.encode(d, s)))  # its rows sum to the bag
        True
        """
        theta = self.word_weights(spectrum)
        m = np.asarray(spectrum.mass, dtype=np.float64)
        a = m / m.sum()
        lam = scale_free_eigenvalues(spectrum, self.n_eigs)
        phi = spectrum.nonzero_vectors(self.n_eigs) * np.sqrt(m.sum())
        h = a @ theta
        P = phi.T @ (a[:, None] * theta)  # (n_eigs, n_words)
        return np.outer(h, h) + (P.T * np.exp(-float(self.time) * lam)) @ P

    def encode(self, spectrum) -> np.ndarray:
        """The co-occurrence's upper triangle, off-diagonal entries doubled (row-major).

        Parameters
        ----------
        spectrum : Spectrum
            What the bag reads.

        Returns
        -------
        (n_features(),) float64 array
            Sums to 1.

        Examples
        --------
        See :meth:`cooccurrence`.
        """
        F = self.cooccurrence(spectrum)
        i, j = np.triu_indices(len(F))
        return F[i, j] * np.where(i == j, 1.0, 2.0)
