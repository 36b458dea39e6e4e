"""What the heat-kernel family shares: scale-free eigenpairs and mass-weighted statistics.

A global descriptor compares shapes, so every time or energy grid it samples is fixed across shapes
and the eigenvalues are put on a scale that does not depend on the shape's size: on an operator whose
mass measures area (``cotangent``, ``robust``), ``lambda * A`` with ``A`` the area, which a uniform
scaling leaves unchanged; the graph operator's eigenvalues are dimensionless already. Eigenvectors
are scaled to ``phi * sqrt(M)`` with ``M`` the total mass, so that their mass-weighted mean square
is 1 on any shape of any size.
"""

from __future__ import annotations

import weakref

import numpy as np

from ..errors import SpecdescError

#: the mass-weighted quantiles that turn a per-point signature into a global one, by default
QUANTILES = (0.1, 0.25, 0.5, 0.75, 0.9)


def scale_free_eigenvalues(spectrum, n: int) -> np.ndarray:
    """The first ``n`` nonzero eigenvalues, times the area where the operator's mass measures area (a
    solid's, ``dim`` 3: times volume^(2/3), the same unit-measure footing)."""
    lam = spectrum.nonzero(n)
    if spectrum.area_mass:
        dim, size = spectrum.dim, spectrum.measure
        if not np.isfinite(size) or size <= 0:
            what = "a positive volume" if dim == 3 else "a positive area"
            raise SpecdescError(f"area normalization needs {what}, got {size}", spectrum.source)
        return lam * float(size) ** (2.0 / dim)
    return lam.copy()


#: spectrum -> {n: its scale-free squares}: the signatures of one shape (a tuning grid holds dozens) share them
_SQUARES: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def scale_free_squares(spectrum, n: int) -> np.ndarray:
    """(n_verts, n) squared eigenvectors ``phi_i(x)^2 * M`` of the first ``n`` nonzero eigenpairs (read-only:
    computed once per spectrum and count, for every signature of the shape)."""
    try:
        memo = _SQUARES.setdefault(spectrum, {})
    except TypeError:  # not weakly referenceable: computed each time
        memo = {}
    if n not in memo:
        phi = spectrum.nonzero_vectors(n)
        sq = phi**2 * float(np.sum(spectrum.mass))
        sq.setflags(write=False)
        memo[n] = sq
    return memo[n]


def log_of(values: np.ndarray) -> np.ndarray:
    """``log`` of a nonnegative signature, a value that underflowed to 0 taken as the smallest positive
    double (a sum of squared eigenvectors is 0 only where every one of them vanishes)."""
    return np.log(np.maximum(values, np.finfo(np.float64).tiny))


def weighted_quantiles(values: np.ndarray, weights: np.ndarray, qs) -> np.ndarray:
    """(len(qs), n_cols) quantiles of each column of ``values`` (n_points, n_cols) under ``weights``:
    the smallest value at which the weight below reaches ``q`` of the total, interpolated
    linearly between the points' mid-weight positions (so that equal weights give numpy's
    ``"linear"``-like midpoints and the quantiles of a constant are that constant)."""
    v = np.asarray(values, dtype=np.float64)
    w = np.asarray(weights, dtype=np.float64)
    if v.ndim == 1:
        v = v[:, None]
    order = np.argsort(v, axis=0, kind="stable")
    vs = np.take_along_axis(v, order, axis=0)
    ws = w[order]
    cum = np.cumsum(ws, axis=0) - 0.5 * ws
    cum /= w.sum()
    out = np.empty((len(qs), v.shape[1]))
    for j in range(v.shape[1]):
        out[:, j] = np.interp(qs, cum[:, j], vs[:, j])
    return out


def surface_summary(values: np.ndarray, mass: np.ndarray, quantiles, *, mean: bool = False) -> np.ndarray:
    """A per-point signature (n_points, n_cols) made global: for each column, its mass-weighted mean
    (with ``mean``) and ``quantiles``, column-major: ``n_cols * (mean + len(quantiles))`` values."""
    w = np.asarray(mass, dtype=np.float64)
    stats = [weighted_quantiles(values, w, [float(x) for x in quantiles])]
    if mean:
        stats.insert(0, ((w @ values) / w.sum())[None, :])
    return np.vstack(stats).T.ravel()


def check_grid(owner, lo: str, hi: str, n: str, positive: bool = True) -> None:
    """``lo < hi`` (both > 0 when ``positive``) and an integer ``n >= 2``."""
    from .base import check_positive_int

    a, b = getattr(owner, lo), getattr(owner, hi)
    name = type(owner).__name__
    if not (isinstance(a, (int, float)) and isinstance(b, (int, float)) and a < b and (a > 0 or not positive)):
        raise SpecdescError(f"{name}: needs {'0 < ' if positive else ''}{lo} < {hi}, got {lo}={a!r}, {hi}={b!r}")
    check_positive_int(owner, n, 2)


def check_quantiles(owner, name: str = "quantiles") -> None:
    q = getattr(owner, name)
    try:
        ok = len(q) >= 1 and all(0.0 <= float(x) <= 1.0 for x in q)
    except TypeError:
        ok = False
    if not ok:
        raise SpecdescError(f"{type(owner).__name__}: {name} must be a non-empty list of numbers in [0, 1], got {q!r}")
