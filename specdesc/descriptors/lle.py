"""The spectrum of locally linear embedding (Roweis and Saul 2000), log-normalized as LESI."""

from __future__ import annotations

import numpy as np

from .base import Descriptor, register_descriptor
from .lesi import log_normalize


@register_descriptor("lle")
class LLE(Descriptor):
    """The first ``n_eigs`` nonzero eigenvalues of LLE's ``M = (I - W)^T (I - W)``, log-normalized.

    ``W`` holds the weights that best rebuild each vertex from its 1-ring (a point from its
    ``n_neighbors`` nearest on a point cloud), regularized as scikit-learn does; see the ``lle``
    operator. The eigenvalues are dimensionless; ``log(m_i) - log(m_1)`` as LESI.

    Parameters
    ----------
    n_eigs : int, default 33
    normalize : bool, default True
    operator : str, default "lle"
    operator_params : dict, optional
        ``{"reg": ...}``; ``{"n_neighbors": ...}`` on point clouds.

    References
    ----------
    Roweis, S. T., Saul, L. K. "Nonlinear dimensionality reduction by locally linear embedding."
    Science 290(5500), 2323-2326 (2000).
    """

    label = "LLE"
    reference = "Roweis, Saul 2000"
    #: the tuning grid (specdesc.evaluation.tuning): the regularization of the 1-ring fits (on a mesh the
    #: neighbours are the 1-ring; a point cloud's ``operator_params.n_neighbors`` can be added from the command line).
    #: mAP rose with reg over 1e-4..0.1 on TOSCA, SHREC'07 and the synthetic set (TOSCA 0.24 -> 0.91 normalized,
    #: 2026-12-20), so the grid reaches up to 1 and leaves out 1e-4, the dearest solve (a seventh of TOSCA's grid)
    search_space = {"operator_params.reg": [1e-3, 1e-2, 1e-1, 1.0], "normalize": [True, False]}

    default_operator = "lle"
    n_eigs: int = 33
    normalize: bool = True

    def values_are_eigenvalues(self) -> bool:
        return not self.normalize

    def compute(self, spectrum) -> np.ndarray:
        m = spectrum.nonzero(self.n_eigs)
        return log_normalize(m) if self.normalize else m.copy()
