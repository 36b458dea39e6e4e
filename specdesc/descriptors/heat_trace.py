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
        check_grid(self, "t_min", "t_max", "n_times")

    def n_features(self) -> int:
        return int(self.n_times)

    def times(self) -> np.ndarray:
        return np.geomspace(self.t_min, self.t_max, int(self.n_times))

    def compute(self, spectrum) -> np.ndarray:
        lam = scale_free_eigenvalues(spectrum, self.n_eigs)
        t = self.times()
        z = np.exp(-np.outer(t, lam)).sum(axis=1)
        n = spectrum.n_verts
        if self.normalization == "empty":
            return z / n
        if self.normalization == "complete":
            return z / (1.0 + (n - 1) * np.exp(-t))
        return z
