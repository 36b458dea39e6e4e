"""The heat trace on a fixed time grid (NetLSD's heat trace signature, Tsitsulin et al. 2018)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from .base import Descriptor, register_descriptor
from .kernels import check_grid, scale_free_eigenvalues

NORMALIZATIONS = ("none", "empty", "complete")


@register_descriptor("heat_trace")
class HeatTrace(Descriptor):
    """``Z(t) = sum_i exp(-t A l_i)`` over the first ``n_eigs`` nonzero eigenvalues ``l_i``, at fixed times.

    ``A`` is the surface area on an operator whose mass measures area (1 on the graph operator): the
    eigenvalues are area-normalized, so that ``Z`` is invariant to uniform scaling (NetLSD's heat trace signature does the same for
    graphs with the normalized Laplacian, whose eigenvalues are dimensionless, as the ``graph``
    operator's are). The times are ``n_times`` log-spaced values in ``[t_min, t_max]``, the same
    for every shape. With ``n_eigs = 100`` the area-normalized eigenvalues reach about
    ``4 pi 100 = 1257`` (Weyl's law), so the terms left out weigh about ``exp(-1257 t)`` of the
    first ones: 3e-6 at the default ``t_min = 0.01``.

    NetLSD's normalizations: ``"empty"`` divides by the trace of the empty graph on as many
    vertices, ``n``; ``"complete"`` by that of the complete graph's normalized Laplacian,
    ``1 + (n - 1) exp(-t)`` (made for the graph operator; with ``n`` the vertices or points of the
    shape after cleaning).

    Parameters
    ----------
    n_eigs : int, default 100
    n_times : int, default 16
    t_min, t_max : float, default 0.01, 1.0
        The time grid (in units of area on area-mass operators: the times of a unit-area shape).
    normalization : {"none", "empty", "complete"}, default "none"
    operator : str, default "cotangent"
    operator_params : dict, optional

    References
    ----------
    Tsitsulin, A., Mottin, D., Karras, P., Bronstein, A., Mueller, E. "NetLSD: hearing the shape of
    a graph." KDD (2018).

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import icosphere
    >>> x = describe(icosphere(2), HeatTrace(n_eigs=20, n_times=4), cache=False)
    >>> x.round(4).tolist()  # decreasing in t
    [7.0435, 1.1401, 0.0148, 0.0]
    """

    label = "heat trace"
    reference = "Gebal, Baerentzen, Aanaes, Larsen 2009"
    #: the tuning grid (specdesc.evaluation.tuning)
    search_space = {"normalization": ["none", "empty", "complete"],
                    "t_min+t_max": [(0.01, 1.0), (0.003, 0.3), (0.03, 3.0)]}

    n_eigs: int = 100
    n_times: int = 16
    t_min: float = 0.01
    t_max: float = 1.0
    normalization: Literal[NORMALIZATIONS] = "none"

    def check_params(self) -> None:
        """Refuse a time grid other than ``0 < t_min < t_max`` with an integer ``n_times >= 2``.

        Raises
        ------
        SpecdescError
            The times are not numbers in that order, or ``n_times`` is not an integer >= 2.

        Examples
        --------
        >>> from specdesc import SpecdescError
        >>> HeatTrace(t_min=0.1, t_max=10.0).check_params()
        >>> try:
        ...     HeatTrace(t_min=0)
        ... except SpecdescError as exc:
        ...     print(exc)
        HeatTrace: needs 0 < t_min < t_max, got t_min=0, t_max=1.0
        """
        check_grid(self, "t_min", "t_max", "n_times")

    def n_features(self) -> int:
        """Length of the descriptor: ``n_times``, one value per time.

        Returns
        -------
        int
            ``n_times``.

        Examples
        --------
        >>> HeatTrace().n_features()
        16
        """
        return int(self.n_times)

    def times(self) -> np.ndarray:
        """The time grid: ``n_times`` log-spaced values from ``t_min`` to ``t_max``, both included.

        Returns
        -------
        (n_times,) float64 array
            Increasing times.

        Examples
        --------
        >>> [round(float(t), 4) for t in HeatTrace(n_times=5).times()]
        [0.01, 0.0316, 0.1, 0.3162, 1.0]
        """
        return np.geomspace(self.t_min, self.t_max, int(self.n_times))

    def compute(self, spectrum) -> np.ndarray:
        """``Z(t)`` of one spectrum at every time of :meth:`times`, divided as ``normalization`` says.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum holding at least ``n_eigs`` nonzero eigenvalues; its ``area`` scales them where
            the operator's mass measures area, its ``n_verts`` is the ``n`` of the normalizations.

        Returns
        -------
        (n_times,) float64 array
            ``sum_i exp(-t A l_i)``; over ``n`` (``"empty"``) or ``1 + (n - 1) exp(-t)`` (``"complete"``).

        Raises
        ------
        SpecdescError
            The spectrum holds too few nonzero eigenvalues, or has no positive area on an area-mass operator.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import icosphere
        >>> d = HeatTrace(n_eigs=20, n_times=4, normalization="empty")
        >>> s = compute_spectrum(icosphere(2), d.request().spec, n_nonzero=20, cache=False)
        >>> s.n_verts
        162
        >>> z = d.compute(s)
        >>> round(float(z[0] * s.n_verts), 4)  # Z(0.01), which the "none" normalization gives
        7.0435
        """
        lam = scale_free_eigenvalues(spectrum, self.n_eigs)
        t = self.times()
        z = np.exp(-np.outer(t, lam)).sum(axis=1)
        n = spectrum.n_verts
        if self.normalization == "empty":
            return z / n
        if self.normalization == "complete":
            return z / (1.0 + (n - 1) * np.exp(-t))
        return z
