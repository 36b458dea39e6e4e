"""The scale-invariant heat kernel signature made global (Bronstein and Kokkinos 2010)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from .base import check_positive_int, register_descriptor
from .hks import heat_kernel_signature
from .kernels import QUANTILES, check_grid, check_quantiles, scale_free_eigenvalues, scale_free_squares
from .signatures import PointSignature


def si_hks(lam: np.ndarray, phi2: np.ndarray, alpha: float, taus: np.ndarray, n_freqs: int) -> np.ndarray:
    """(n_points, n_freqs) ``|DFT_w(d/dtau log HKS(x, alpha^tau))|`` for ``w = 0..n_freqs-1``."""
    h = heat_kernel_signature(lam, phi2, alpha**taus)
    logh = np.log(np.maximum(h, np.finfo(float).tiny))
    return np.abs(np.fft.rfft(np.diff(logh, axis=1), axis=1))[:, :n_freqs]


@register_descriptor("sihks")
class SIHKS(PointSignature):
    """Mass-weighted mean and quantiles of the scale-invariant HKS.

    Bronstein and Kokkinos sample the HKS at ``t = alpha^tau`` on a regular grid of ``tau``: a
    scaling of the shape by ``s`` multiplies the HKS by ``s^-2`` and shifts it in ``tau`` by
    ``log_alpha s^2``; the logarithm turns the factor into a constant, the derivative in ``tau``
    removes it, and the magnitude of the discrete Fourier transform removes the shift (for a shift
    by whole samples of a signal that has decayed at both ends). Here the eigenpairs are also area-
    normalized, as for every descriptor of the family, so a uniform scaling changes nothing at all
    and the construction's invariance serves local, non-uniform scalings. The first ``n_freqs``
    magnitudes at every point are made global by their mass-weighted mean and ``quantiles``:
    ``n_freqs * (1 + len(quantiles))`` values, frequency-major.

    Parameters
    ----------
    n_eigs : int, default 100
    alpha : float, default 2.0
    tau_min, tau_max : float, default -10.0, 0.0
        ``t`` from ``2^-10 = 0.001`` to 1 (times of a unit-area shape). Chosen by ``experiment=tuning``
        (2026-12-20), with ``n_freqs``: TOSCA and SHREC'07 both chose (-10, 0) and 3 magnitudes (with 50
        and 15 eigenpairs); those two alone beat the old (-7, 1) and 6 on both (TOSCA mAP / FT 0.728 /
        0.609 -> 0.792 / 0.691, SHREC'07 0.325 / 0.287 -> 0.389 / 0.348). The old ones are the named
        setting ``"hand_set"``.
    n_tau : int, default 33
        Samples of ``tau`` (steps of 5/16 with the defaults).
    n_freqs : int, default 3
        Fourier magnitudes kept (Bronstein and Kokkinos keep the first 6, ``"hand_set"``).
    quantiles : tuple of float, default (0.1, 0.25, 0.5, 0.75, 0.9)
    operator : str, default "cotangent"
    operator_params : dict, optional

    References
    ----------
    Bronstein, M. M., Kokkinos, I. "Scale-invariant heat kernel signatures for non-rigid shape
    recognition." CVPR, 1704-1711 (2010).

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import blob
    >>> d = SIHKS(n_eigs=10, n_tau=9, n_freqs=2)
    >>> mesh = blob(2)
    >>> x = describe(mesh, d, cache=False)
    >>> x.shape  # 2 frequencies: the mean and 5 quantiles of each
    (12,)
    >>> bool(np.allclose(describe(mesh.with_verts(2.0 * mesh.verts), d, cache=False), x))  # scale invariant
    True
    """

    label = "SI-HKS"
    reference = "Bronstein, Kokkinos 2010"
    #: the tuning grid (specdesc.evaluation.tuning)
    search_space = {"n_eigs": [15, 50, 100], "tau_min+tau_max": [(-7.0, 1.0), (-10.0, 0.0)], "n_freqs": [3, 6]}
    named_settings = {"hand_set": {"tau_min": -7.0, "tau_max": 1.0, "n_freqs": 6}}  # the defaults before the tuning

    summary_mean = True
    n_eigs: int = 100
    alpha: float = 2.0
    tau_min: float = -10.0
    tau_max: float = 0.0
    n_tau: int = 33
    n_freqs: int = 3
    quantiles: tuple = QUANTILES

    def check_params(self) -> None:
        """Refuse a ``tau`` grid out of order, ``alpha <= 1``, ``n_freqs`` out of range, or bad ``quantiles``.

        ``tau_min < tau_max`` (of any sign) with an integer ``n_tau >= 2``; ``n_freqs`` an integer from 1
        to ``n_tau // 2``; ``quantiles`` a non-empty list of numbers in [0, 1].

        Raises
        ------
        SpecdescError
            A parameter that breaks one of these rules.

        Examples
        --------
        >>> SIHKS(n_tau=9, n_freqs=4).check_params()
        >>> try:
        ...     SIHKS(n_tau=9, n_freqs=5)
        ... except SpecdescError as exc:
        ...     print(exc)
        SIHKS: n_freqs=5 exceeds the 4 distinct Fourier terms of 9 samples
        """
        check_grid(self, "tau_min", "tau_max", "n_tau", positive=False)
        if not (isinstance(self.alpha, (int, float)) and self.alpha > 1):
            raise SpecdescError(f"SIHKS: alpha must be a number > 1, got {self.alpha!r}")
        check_positive_int(self, "n_freqs")
        if self.n_freqs > int(self.n_tau) // 2:  # the DFT of n_tau - 1 differences has n_tau // 2 distinct terms
            raise SpecdescError(f"SIHKS: n_freqs={self.n_freqs} exceeds the {int(self.n_tau) // 2} distinct "
                                f"Fourier terms of {self.n_tau} samples")
        check_quantiles(self)

    def n_values(self) -> int:
        """Columns of :meth:`pointwise`: ``n_freqs``.

        Returns
        -------
        int
            ``n_freqs``; the descriptor has ``n_freqs * (1 + len(quantiles))`` values.

        Examples
        --------
        >>> d = SIHKS()
        >>> d.n_values(), d.n_features()
        (3, 18)
        """
        return int(self.n_freqs)

    def pointwise(self, spectrum) -> np.ndarray:
        """The first ``n_freqs`` Fourier magnitudes of ``d/dtau log HKS(x, alpha^tau)`` at every vertex (point).

        The HKS is sampled at ``t = alpha^tau`` for ``n_tau`` values of ``tau`` from ``tau_min`` to
        ``tau_max``; the derivative is the difference of successive samples.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum holding at least ``n_eigs`` nonzero eigenpairs, eigenvectors included.

        Returns
        -------
        (n_points, n_freqs) float64 array
            Nonnegative magnitudes, frequency 0 first; one row per vertex of the cleaned shape.

        Raises
        ------
        SpecdescError
            The spectrum holds too few eigenpairs or no eigenvectors, or has no positive area on an
            area-mass operator.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import blob
        >>> d = SIHKS(n_eigs=10, n_tau=9, n_freqs=2)
        >>> s = compute_spectrum(blob(2), d.request().spec, n_nonzero=10, vectors=True, cache=False)
        >>> p = d.pointwise(s)
        >>> p.shape, bool((p >= 0).all())
        ((162, 2), True)
        """
        lam = scale_free_eigenvalues(spectrum, self.n_eigs)
        taus = np.linspace(self.tau_min, self.tau_max, int(self.n_tau))
        return si_hks(lam, scale_free_squares(spectrum, self.n_eigs), float(self.alpha), taus, int(self.n_freqs))
