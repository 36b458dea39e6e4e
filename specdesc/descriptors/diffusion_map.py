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
        if isinstance(self.alpha, bool) or not (isinstance(self.alpha, (int, float)) and 0 <= self.alpha <= 1):
            raise SpecdescError(f"DiffusionMap: alpha must be a number in [0, 1], got {self.alpha!r}")

    def operator_defaults(self) -> dict:
        return {"alpha": float(self.alpha), "t_rule": self.t_rule}

    def values_are_eigenvalues(self) -> bool:
        return not self.normalize

    def compute(self, spectrum) -> np.ndarray:
        mu = spectrum.nonzero(self.n_eigs)
        return log_normalize(mu) if self.normalize else mu.copy()
