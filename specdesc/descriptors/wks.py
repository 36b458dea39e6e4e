"""The wave kernel signature made global (Aubry, Schlickewei, Cremers 2011)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from .base import register_descriptor
from .kernels import QUANTILES, check_grid, log_of, check_quantiles, scale_free_eigenvalues, scale_free_squares
from .signatures import PointSignature


def wave_kernel_signature(lam: np.ndarray, phi2: np.ndarray, energies: np.ndarray, sigma: float) -> np.ndarray:
    """(n_points, n_energies) ``WKS(x, e) = sum_i phi_i(x)^2 g_i(e) / sum_i g_i(e)`` with
    ``g_i(e) = exp(-(e - log l_i)^2 / (2 sigma^2))``, the Gaussians normalized in log space so that
    none underflows (an energy far from every eigenvalue gets the nearest ones' weights)."""
    if not (lam > 0).all():
        raise SpecdescError("the wave kernel signature needs positive eigenvalues")
    a = -((energies[None, :] - np.log(lam)[:, None]) ** 2) / (2.0 * sigma**2)  # (n_eigs, n_energies)
    g = np.exp(a - a.max(axis=0, keepdims=True))
    return phi2 @ (g / g.sum(axis=0, keepdims=True))


@register_descriptor("wks")
class WKS(PointSignature):
    """Mass-weighted quantiles over the surface of the wave kernel signature at fixed energies.

    The WKS is the probability of a quantum particle of log-energy ``e`` to be measured at ``x``:
    ``sum_i phi_i(x)^2 g_i(e) / sum_i g_i(e)``, ``g_i`` a Gaussian of width ``sigma`` around
    ``log l_i``. The eigenpairs are area-normalized (``A l_i``, ``phi_i^2 A``), so the fixed grid
    of ``n_energies`` log-energies in ``[e_min, e_max]`` means the same on every shape and the
    signature is unchanged by a uniform scaling. Area-normalized eigenvalues follow Weyl's law,
    ``A l_i ~ 4 pi i``: the default range, ``e^1.5 = 4.5`` to ``e^7 = 1100``, spans the first 100.
    The descriptor keeps the mass-weighted ``quantiles`` of ``WKS(., e)`` for every energy:
    ``n_energies * len(quantiles)`` values, energy-major.

    Parameters
    ----------
    n_eigs : int, default 100
    n_energies : int, default 8
    e_min, e_max : float, default 1.5, 7.0
        Natural logarithms of area-normalized eigenvalues.
    sigma : float, default 0.8
        The Gaussians' width in log-energy. Chosen by ``experiment=tuning`` (2026-12-20): TOSCA chose
        0.8 and SHREC'07 chose 0.8 with log values; 0.8 alone beats the old 0.4 on both (TOSCA mAP / FT
        0.965 / 0.926 -> 0.991 / 0.975, SHREC'07 0.478 / 0.440 -> 0.543 / 0.490). Aubry et al.'s 7 times
        the spacing of 100 energies over the spectrum's log range, about 0.4 here, is the named setting
        ``"hand_set"``.
    quantiles : tuple of float, default (0.1, 0.25, 0.5, 0.75, 0.9)
    log : bool, default False
        Summarize ``log WKS(x, e)`` instead.
    operator : str, default "cotangent"
    operator_params : dict, optional

    References
    ----------
    Aubry, M., Schlickewei, U., Cremers, D. "The wave kernel signature: a quantum mechanical
    approach to shape analysis." ICCV Workshops, 1626-1633 (2011).

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import blob
    >>> x = describe(blob(2), WKS(n_eigs=20, n_energies=4), cache=False)
    >>> x.shape  # 4 energies, 5 quantiles each
    (20,)
    """

    label = "WKS"
    reference = "Aubry, Schlickewei, Cremers 2011"
    #: the tuning grid (specdesc.evaluation.tuning)
    search_space = {"n_eigs": [15, 50, 100], "e_min+e_max": [(1.5, 7.0), (1.0, 5.5)], "sigma": [0.2, 0.4, 0.8],
                    "log": [False, True]}
    named_settings = {"hand_set": {"sigma": 0.4}}  # the default before the tuning

    n_eigs: int = 100
    n_energies: int = 8
    e_min: float = 1.5
    e_max: float = 7.0
    sigma: float = 0.8
    quantiles: tuple = QUANTILES
    log: bool = False

    def check_params(self) -> None:
        """Refuse an energy grid out of order, a ``sigma`` that is not positive, or bad ``quantiles``.

        ``e_min < e_max`` (of any sign) with an integer ``n_energies >= 2``; ``sigma > 0``; ``quantiles``
        a non-empty list of numbers in [0, 1].

        Raises
        ------
        SpecdescError
            A parameter that breaks one of these rules.

        Examples
        --------
        >>> WKS(sigma=0.4).check_params()
        >>> try:
        ...     WKS(sigma=0)
        ... except SpecdescError as exc:
        ...     print(exc)
        WKS: sigma must be a positive number, got 0
        """
        check_grid(self, "e_min", "e_max", "n_energies", positive=False)
        if not (isinstance(self.sigma, (int, float)) and self.sigma > 0):
            raise SpecdescError(f"WKS: sigma must be a positive number, got {self.sigma!r}")
        check_quantiles(self)

    def n_values(self) -> int:
        """Columns of :meth:`pointwise`: ``n_energies``.

        Returns
        -------
        int
            ``n_energies``; the descriptor has ``n_energies * len(quantiles)`` values.

        Examples
        --------
        >>> d = WKS()
        >>> d.n_values(), d.n_features()
        (8, 40)
        """
        return int(self.n_energies)

    def pointwise(self, spectrum) -> np.ndarray:
        """``WKS(x, e)`` at every vertex (point) ``x`` and every energy ``e`` of the grid, area-normalized.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum holding at least ``n_eigs`` nonzero eigenpairs, eigenvectors included.

        Returns
        -------
        (n_points, n_energies) float64 array
            One row per vertex of the cleaned shape; ``log WKS`` with ``log``.

        Raises
        ------
        SpecdescError
            The spectrum holds too few eigenpairs, no eigenvectors or an eigenvalue that is not positive,
            or has no positive area on an area-mass operator.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import blob
        >>> d = WKS(n_eigs=20, n_energies=4)
        >>> s = compute_spectrum(blob(2), d.request().spec, n_nonzero=20, vectors=True, cache=False)
        >>> w = d.pointwise(s)
        >>> w.shape
        (162, 4)
        >>> bool(np.allclose(s.mass @ w / s.mass.sum(), 1.0))  # a probability density: mean 1 at every energy
        True
        """
        lam = scale_free_eigenvalues(spectrum, self.n_eigs)
        w = wave_kernel_signature(lam, scale_free_squares(spectrum, self.n_eigs),
                                  np.linspace(self.e_min, self.e_max, int(self.n_energies)), float(self.sigma))
        return log_of(w) if self.log else w
