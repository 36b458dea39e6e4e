"""The diffusion-map spectrum (Coifman and Lafon 2006), log-normalized as LESI."""

from __future__ import annotations

from typing import Literal

import numpy as np

from ..errors import SpecdescError
from ..operators.graph import T_RULES
from .base import Descriptor, register_descriptor
from .lesi import log_normalize


@register_descriptor("diffusion_map")
class DiffusionMap(Descriptor):
    """The first ``n_eigs`` nonzero eigenvalues of the alpha-normalized heat-kernel graph, log-normalized.

    The operator is LESI's graph (the mesh's edges, or a point cloud's kNN graph) with Coifman and
    Lafon's normalization: ``W_a = Q^-a W Q^-a`` (``Q`` the degrees), ``(D_a - W_a) y = mu D_a y``.
    ``alpha = 0`` is LESI's problem; ``alpha = 1`` makes the limit operator the Laplace-Beltrami
    operator whatever the density of the samples, for a kernel that decays within the neighbourhood.
    The descriptor sets ``alpha`` and ``t_rule`` on the graph (overridable through
    ``operator_params``). Measured on a sphere sampled with density ``1 + 0.8 z`` (6,000 points, 30
    neighbours), the mean error of the ratios ``mu_i / mu_1`` against ``l(l+1) / 2`` (l = 1..3) is
    0.66 at alpha 0 and 0.10 at alpha 1 with ``t_rule="median"``, but 0.37 and 0.31 with the
    paper's ``dmax``, whose weights stay within ``[e^-1/2, 1]``: that kernel is too flat for the
    normalization to act. The default is nonetheless ``dmax``, because ``median`` is ill-posed on
    meshes with a few long edges: on TOSCA's david0 the longest edge is 16 times the median, its
    weight ``exp(-16^2 / 2) = 3e-59``, the graph all but falls apart, and the near-zero eigenvalue
    it then has cannot be resolved (13 of TOSCA's 76 meshes failed so). Use ``t_rule="median"`` on
    point clouds, or meshes of even edges. On a mesh's 1-ring graph the degrees follow the
    valence more than the density, and alpha = 1 did not bring the ratios closer on a warped
    icosphere.

    Parameters
    ----------
    n_eigs : int, default 33
    alpha : float in [0, 1], default 1.0
    t_rule : {"dmax", "median"}, default "dmax"
    normalize : bool, default True
        ``log(mu_i) - log(mu_1)`` as LESI; False gives the eigenvalues.
    operator : str, default "graph"
        Only operators with the ``alpha`` parameter (``graph``).
    operator_params : dict, optional

    References
    ----------
    Coifman, R. R., Lafon, S. "Diffusion maps." Applied and Computational Harmonic Analysis 21(1),
    5-30 (2006).

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import icosphere
    >>> x = describe(icosphere(2), DiffusionMap(n_eigs=5), cache=False)
    >>> x.round(4).tolist()  # log(mu_i / mu_1): the first three are the sphere's threefold mu_1
    [0.0, 0.0, 0.0, 1.0724, 1.0724]
    """

    label = "diffusion map"
    reference = "Coifman, Lafon 2006"
    #: the tuning grid (specdesc.evaluation.tuning): each (alpha, t_rule) is a graph of its own
    search_space = {"alpha": [0.0, 0.5, 1.0], "t_rule": ["dmax", "median"]}

    default_operator = "graph"
    n_eigs: int = 33
    alpha: float = 1.0
    t_rule: Literal[T_RULES] = "dmax"
    normalize: bool = True

    def check_params(self) -> None:
        """Refuse an ``alpha`` that is not a number in [0, 1].

        Raises
        ------
        SpecdescError
            ``alpha`` is a bool, not a number, or outside [0, 1].

        Examples
        --------
        >>> DiffusionMap(alpha=0.5).check_params()
        >>> try:
        ...     DiffusionMap(alpha=1.5)
        ... except SpecdescError as exc:
        ...     print(exc)
        DiffusionMap: alpha must be a number in [0, 1], got 1.5
        """
        if isinstance(self.alpha, bool) or not (isinstance(self.alpha, (int, float)) and 0 <= self.alpha <= 1):
            raise SpecdescError(f"DiffusionMap: alpha must be a number in [0, 1], got {self.alpha!r}")

    def operator_defaults(self) -> dict:
        """The descriptor's ``alpha`` and ``t_rule``, set on the operator unless ``operator_params`` sets them.

        Whatever the operator: one without these parameters (any but ``graph``) is refused by
        :meth:`request`.

        Returns
        -------
        dict
            ``{"alpha": float(alpha), "t_rule": t_rule}``.

        Examples
        --------
        >>> DiffusionMap(alpha=0.5).operator_defaults()
        {'alpha': 0.5, 't_rule': 'dmax'}
        """
        return {"alpha": float(self.alpha), "t_rule": self.t_rule}

    def values_are_eigenvalues(self) -> bool:
        """True without ``normalize`` (the values are the eigenvalues ``mu_i``), False with it.

        Returns
        -------
        bool
            ``not normalize``.

        Examples
        --------
        >>> DiffusionMap().values_are_eigenvalues(), DiffusionMap(normalize=False).values_are_eigenvalues()
        (False, True)
        """
        return not self.normalize

    def compute(self, spectrum) -> np.ndarray:
        """The first ``n_eigs`` nonzero eigenvalues ``mu_i`` of one spectrum, log-normalized with ``normalize``.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum holding at least ``n_eigs`` nonzero eigenvalues (of the alpha-normalized graph:
            :meth:`request`).

        Returns
        -------
        (n_eigs,) float64 array
            ``log(mu_i) - log(mu_1)`` (first entry 0) with ``normalize``, else a copy of the ``mu_i``.

        Raises
        ------
        SpecdescError
            The spectrum holds too few nonzero eigenvalues, or (with ``normalize``) one that is not positive.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import icosphere
        >>> d = DiffusionMap(n_eigs=5, normalize=False)
        >>> s = compute_spectrum(icosphere(2), d.request().spec, n_nonzero=5, cache=False)
        >>> s.params["alpha"]
        1.0
        >>> d.compute(s).round(4).tolist()
        [0.0443, 0.0443, 0.0443, 0.1295, 0.1295]
        """
        mu = spectrum.nonzero(self.n_eigs)
        return log_normalize(mu) if self.normalize else mu.copy()
