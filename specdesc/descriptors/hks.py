"""The heat kernel signature made global (Sun, Ovsjanikov, Guibas 2009)."""

from __future__ import annotations

import numpy as np

from .base import register_descriptor
from .kernels import QUANTILES, check_grid, log_of, check_quantiles, scale_free_eigenvalues, scale_free_squares
from .signatures import PointSignature


def heat_kernel_signature(lam: np.ndarray, phi2: np.ndarray, times: np.ndarray) -> np.ndarray:
    """(n_points, n_times) ``HKS(x, t) = sum_i exp(-t l_i) phi_i(x)^2`` (nonzero eigenpairs only)."""
    return phi2 @ np.exp(-np.outer(lam, times))


@register_descriptor("hks")
class HKS(PointSignature):
    """Mass-weighted quantiles over the surface of the heat kernel signature at fixed times.

    ``HKS(x, t) = sum_i exp(-t l_i) phi_i(x)^2`` over the first ``n_eigs`` nonzero eigenpairs (the
    constant zero mode would add ``1/A`` everywhere), on area-normalized eigenpairs
    (``A l_i``, ``phi_i^2 A``: unchanged by a uniform scaling). For each of the ``n_times``
    log-spaced times in ``[t_min, t_max]``, the same for every shape, the descriptor keeps the
    mass-weighted ``quantiles`` of ``HKS(., t)`` over the surface: ``n_times * len(quantiles)``
    values, time-major. (The mass-weighted mean is the heat trace over the area, which
    ``heat_trace`` is; the quantiles say how the heat is spread.)

    Parameters
    ----------
    n_eigs : int, default 15
        Chosen by ``experiment=tuning`` (2026-12-20): the setting chosen by mAP on TOSCA (15, log, t in
        [0.003, 0.3]) and the one chosen on SHREC'07 (15, raw, t in [0.01, 1]) agree on 15
        eigenpairs, which alone beats the old 100 on both (TOSCA mAP / FT 0.931 / 0.883 -> 0.953 /
        0.911, SHREC'07 0.541 / 0.481 -> 0.543 / 0.482). They disagree on the rest: the named
        setting ``"plain"`` (15, log, t in [0.003, 0.3]) scores TOSCA FT 0.964 but SHREC'07 mAP 0.540,
        below the default's 0.543 there, so it is not the default. ``"hand_set"`` is the old 100.
    n_times : int, default 8
    t_min, t_max : float, default 0.01, 1.0
        Times of a unit-area shape (Sun et al.'s range, ``4 ln 10 / l_max`` to ``4 ln 10 / l_1``,
        is about 0.007 to 0.3-2 on area-normalized spectra of 100 eigenvalues).
    quantiles : tuple of float, default (0.1, 0.25, 0.5, 0.75, 0.9)
    log : bool, default False
        Summarize ``log HKS(x, t)`` instead (its quantiles are the logs of the HKS's, but the
        Euclidean distance then weighs every time alike, where raw values weigh the short times,
        whose heat is largest, most).
    operator : str, default "cotangent"
    operator_params : dict, optional

    References
    ----------
    Sun, J., Ovsjanikov, M., Guibas, L. "A concise and provably informative multi-scale signature
    based on heat diffusion." Computer Graphics Forum 28(5), 1383-1392 (SGP 2009).

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import blob
    >>> x = describe(blob(2), HKS(n_eigs=10, n_times=3), cache=False)
    >>> x.shape  # 3 times, 5 quantiles each
    (15,)
    >>> q = x.reshape(3, 5)
    >>> bool((q[:, 1:] >= q[:, :-1]).all())  # the quantiles of each time increase
    True
    """

    label = "HKS"
    reference = "Sun, Ovsjanikov, Guibas 2009"
    #: the tuning grid (specdesc.evaluation.tuning)
    search_space = {"n_eigs": [15, 50, 100], "t_min+t_max": [(0.01, 1.0), (0.003, 0.3)], "log": [False, True]}
    named_settings = {"hand_set": {"n_eigs": 100},  # the default before the tuning
                      "plain": {"n_eigs": 15, "log": True, "t_min": 0.003, "t_max": 0.3}}  # TOSCA's choice

    n_eigs: int = 15
    n_times: int = 8
    t_min: float = 0.01
    t_max: float = 1.0
    quantiles: tuple = QUANTILES
    log: bool = False

    def check_params(self) -> None:
        """Refuse a time grid other than ``0 < t_min < t_max``, ``n_times >= 2``, and quantiles outside [0, 1].

        Raises
        ------
        SpecdescError
            The times are not numbers in that order, ``n_times`` is not an integer >= 2, or ``quantiles``
            is empty or holds a value that is not a number in [0, 1].

        Examples
        --------
        >>> from specdesc import SpecdescError
        >>> HKS(quantiles=(0.5,)).check_params()
        >>> try:
        ...     HKS(quantiles=(0.5, 1.5))
        ... except SpecdescError as exc:
        ...     print(exc)
        HKS: quantiles must be a non-empty list of numbers in [0, 1], got (0.5, 1.5)
        """
        check_grid(self, "t_min", "t_max", "n_times")
        check_quantiles(self)

    def n_values(self) -> int:
        """Columns of :meth:`pointwise`: ``n_times``.

        Returns
        -------
        int
            ``n_times``; the descriptor has ``n_times * len(quantiles)`` values.

        Examples
        --------
        >>> d = HKS()
        >>> d.n_values(), d.n_features()
        (8, 40)
        """
        return int(self.n_times)

    def pointwise(self, spectrum) -> np.ndarray:
        """``HKS(x, t)`` at every vertex (point) ``x`` and every time ``t`` of the grid, area-normalized.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum holding at least ``n_eigs`` nonzero eigenpairs, eigenvectors included.

        Returns
        -------
        (n_points, n_times) float64 array
            One row per vertex of the cleaned shape; ``log HKS`` with ``log`` (a value that underflowed
            to 0 taken as the smallest positive double).

        Raises
        ------
        SpecdescError
            The spectrum holds too few eigenpairs or no eigenvectors, or has no positive area on an
            area-mass operator.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.descriptors import HeatTrace
        >>> from specdesc.mesh.shapes import blob
        >>> d = HKS(n_eigs=10, n_times=3)
        >>> s = compute_spectrum(blob(2), d.request().spec, n_nonzero=10, vectors=True, cache=False)
        >>> h = d.pointwise(s)
        >>> h.shape
        (162, 3)
        >>> mean = s.mass @ h / s.mass.sum()  # the mass-weighted mean is the heat trace
        >>> bool(np.allclose(mean, HeatTrace(n_eigs=10, n_times=3).compute(s)))
        True
        """
        lam = scale_free_eigenvalues(spectrum, self.n_eigs)
        h = heat_kernel_signature(lam, scale_free_squares(spectrum, self.n_eigs),
                                  np.geomspace(self.t_min, self.t_max, int(self.n_times)))
        return log_of(h) if self.log else h
