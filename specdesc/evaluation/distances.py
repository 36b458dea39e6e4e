"""Pairwise distances between descriptor vectors.

``euclidean`` (default), ``l1`` and ``cosine`` (scipy), ``chi2`` for histograms (GPS), and ``wesd`` /
``nwesd`` for descriptors whose values are eigenvalues (Shape-DNA): the weighted spectral distance
of Konukoglu, Glocker, Criminisi and Pohl (2013),

    rho_p(lambda, xi) = ( sum_n ( |lambda_n - xi_n| / (lambda_n xi_n) )^p )^(1/p),  p = 2,

which weighs a difference in the n-th eigenvalues by how much that eigenvalue says about the shape
(``|1/xi_n - 1/lambda_n|``), so that the high, noisy ones count less.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.distance import cdist

from ..errors import SpecdescError

SCIPY = {"euclidean": "euclidean", "l2": "euclidean", "l1": "cityblock", "cityblock": "cityblock", "cosine": "cosine"}
METRICS = (*SCIPY, "chi2", "wesd", "nwesd")
#: WESD's exponent (Konukoglu et al. take p = 2; the series converges for p > d/2 = 1 on surfaces)
WESD_P = 2.0


#: the distances between spectra, which need positive eigenvalues
SPECTRAL = ("wesd", "nwesd")


def check_distance(metric: str, *, eigenvalues: bool | None = None, what: str = "the descriptor") -> str:
    """``metric`` if it is a known distance, else an error listing them (with the closest).

    ``eigenvalues=False`` says that the features to be compared are not positive eigenvalues
    (:meth:`specdesc.Descriptor.values_are_eigenvalues`): a spectral distance is then refused
    before any work, naming ``what``.

    Parameters
    ----------
    metric : str
        A distance name: ``euclidean`` (or ``l2``), ``l1`` (or ``cityblock``), ``cosine``, ``chi2``,
        ``wesd`` or ``nwesd``.
    eigenvalues : bool or None, default None
        Whether the features are positive eigenvalues; only ``False`` refuses ``wesd`` and ``nwesd``
        (None: not known, nothing refused).
    what : str, default "the descriptor"
        What the features are of, for the message.

    Returns
    -------
    str
        ``metric``, unchanged.

    Raises
    ------
    SpecdescError
        ``metric`` is not a known distance (the message suggests the closest name), or it is a
        spectral distance and ``eigenvalues`` is False.

    See Also
    --------
    pairwise_distances : computes the distances.

    Examples
    --------
    >>> check_distance("l1")
    'l1'
    >>> try:
    ...     check_distance("euclid")
    ... except SpecdescError as e:
    ...     print(e)
    unknown distance 'euclid'; choose one of euclidean, l1, cosine, chi2, wesd, nwesd. Did you mean 'euclidean'?
    >>> try:
    ...     check_distance("wesd", eigenvalues=False, what="lesi")
    ... except SpecdescError as e:
    ...     print(str(e)[:60])
    wesd is a distance between spectra (positive eigenvalues); l
    """
    if metric not in METRICS:
        import difflib

        close = difflib.get_close_matches(str(metric), list(METRICS), n=1)
        raise SpecdescError(f"unknown distance {metric!r}; choose one of euclidean, l1, cosine, chi2, wesd, nwesd"
                            + (f". Did you mean {close[0]!r}?" if close else ""))
    if metric in SPECTRAL and eigenvalues is False:
        raise SpecdescError(f"{metric} is a distance between spectra (positive eigenvalues); {what}'s values are not "
                            f"eigenvalues (a log-normalized spectrum starts at 0; LESI, LLE and the diffusion map "
                            f"give their eigenvalues with normalize=false): choose another distance")
    return metric


def pairwise_distances(X: np.ndarray, metric: str = "euclidean", Y: np.ndarray | None = None) -> np.ndarray:
    """(n, n) distances between the rows of ``X`` (or (n, m) from them to those of ``Y``).

    ``euclidean``, ``l1`` and ``cosine`` are scipy's (:func:`scipy.spatial.distance.cdist`); ``chi2``,
    ``wesd`` and ``nwesd`` are computed here, in chunks of 64 rows.

    Parameters
    ----------
    X : (n, d) array_like of float
        One descriptor vector per row.
    metric : {"euclidean", "l1", "cosine", "chi2", "wesd", "nwesd"}, default "euclidean"
        ``l2`` and ``cityblock`` are accepted as the names of ``euclidean`` and ``l1``.
        ``chi2``: ``1/2 sum (x - y)^2 / (x + y)`` (terms with ``x + y = 0`` count 0), for
        non-negative histograms. ``wesd``: :func:`wesd` with ``p = 2``, for positive eigenvalues;
        ``nwesd`` its normalized form, in [0, 1).
    Y : (m, d) array_like of float, optional
        The rows to measure the distances to; default: ``X`` itself.

    Returns
    -------
    (n, n) or (n, m) ndarray of float64
        ``D[i, j]``, the distance from row ``i`` of ``X`` to row ``j`` of ``Y`` (or of ``X``, then with
        the diagonal set to exactly 0).

    Raises
    ------
    SpecdescError
        An unknown ``metric``; ``X`` or ``Y`` not 2-D, or with different numbers of columns; negative
        values under ``chi2``; values <= 0 under ``wesd`` or ``nwesd``.

    See Also
    --------
    check_distance : the names, checked before any work.

    References
    ----------
    .. [1] E. Konukoglu, B. Glocker, A. Criminisi, K. M. Pohl, "WESD -- Weighted Spectral Distance for
       Measuring Shape Dissimilarity", IEEE Transactions on Pattern Analysis and Machine Intelligence
       35(9), 2013 (``wesd``).

    Examples
    --------
    >>> import numpy as np
    >>> X = np.array([[1.0, 2.0], [2.0, 4.0], [4.0, 4.0]])
    >>> pairwise_distances(X, "l1").tolist()
    [[0.0, 3.0, 5.0], [3.0, 0.0, 2.0], [5.0, 2.0, 0.0]]
    >>> D = pairwise_distances(X[:1], "wesd", Y=X)  # |1/2 - 1/1| and |1/4 - 1/2| for the second row
    >>> D.shape, [round(float(x), 4) for x in D[0]]
    ((1, 3), [0.0, 0.559, 0.7906])
    """
    check_distance(metric)
    X = np.asarray(X, dtype=np.float64)
    Z = X if Y is None else np.asarray(Y, dtype=np.float64)
    for A in (X, Z):
        if A.ndim != 2:
            raise SpecdescError(f"features must be a 2-D array (n_shapes, d), got shape {A.shape}")
    if X.shape[1] != Z.shape[1]:
        raise SpecdescError(f"queries have {X.shape[1]} features, the database {Z.shape[1]}")
    if metric in SCIPY:
        D = cdist(X, Z, metric=SCIPY[metric])
    elif metric == "chi2":
        if (X < 0).any() or (Z < 0).any():
            raise SpecdescError("the chi2 distance is for non-negative histograms; the features have negative values")
        D = _rows(X, Z, _chi2)
    else:
        if not ((X > 0).all() and (Z > 0).all()):
            raise SpecdescError(f"{metric} is a distance between spectra: it needs positive eigenvalues (Shape-DNA's, "
                                f"not log-normalized or DFT features); the features have values <= 0 (LESI's "
                                f"and the other log-normalized descriptors' first value is 0: use their "
                                f"normalize=false)")
        D = _rows(X, Z, lambda a, b: wesd(a, b, WESD_P, normalized=metric == "nwesd"))
    if Y is None:
        np.fill_diagonal(D, 0.0)
    return D


def _rows(X, Z, f, chunk: int = 64) -> np.ndarray:
    """``f(X[i:j, None, :], Z[None, :, :])`` in chunks of rows: (n, m)."""
    out = np.empty((len(X), len(Z)))
    for i in range(0, len(X), chunk):
        out[i : i + chunk] = f(X[i : i + chunk, None, :], Z[None, :, :])
    return out


def _chi2(a, b):
    s = a + b
    d2 = (a - b) ** 2
    return 0.5 * np.divide(d2, s, out=np.zeros(np.broadcast_shapes(a.shape, b.shape)), where=s > 0).sum(axis=-1)


def wesd(lam, xi, p: float = WESD_P, *, normalized: bool = False):
    """WESD ``rho_p`` between eigenvalue sequences (broadcast over leading axes; the last is ``n``).

    ``normalized=True`` divides by the largest value the sum could take for these eigenvalues,
    ``(sum_n max(1/lambda_n, 1/xi_n)^p)^(1/p)`` (each term ``|1/xi_n - 1/lambda_n|`` is at most
    ``max(1/lambda_n, 1/xi_n)``), so that it lies in [0, 1); Konukoglu et al.'s nWESD divides
    by a bound from Weyl's law and the shapes' volumes instead, which this does not reproduce.
    """
    lam, xi = np.asarray(lam, dtype=np.float64), np.asarray(xi, dtype=np.float64)
    terms = np.abs(1.0 / xi - 1.0 / lam)  # = |lambda - xi| / (lambda xi)
    rho = (terms**p).sum(axis=-1) ** (1.0 / p)
    if not normalized:
        return rho
    bound = (np.maximum(1.0 / lam, 1.0 / xi) ** p).sum(axis=-1) ** (1.0 / p)
    return rho / bound
