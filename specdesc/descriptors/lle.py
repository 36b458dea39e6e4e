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
        ``{"reg": ...}``, default 1.0 here (the operator's own is scikit-learn's 1e-3);
        ``{"n_neighbors": ...}`` on point clouds. Chosen by ``experiment=tuning`` (2026-12-20): TOSCA
        chose reg 1 unnormalized and SHREC'07 reg 1 normalized; reg 1 alone beats 1e-3 on both (TOSCA
        mAP / FT 0.379 / 0.339 -> 0.956 / 0.925, SHREC'07 0.187 / 0.186 -> 0.482 / 0.443). A strong
        regularization pulls the weights towards the 1-ring's plain average, and the operator towards
        the squared umbrella Laplacian of the connectivity alone: TOSCA's poses of a class share one
        triangulation, which such an operator tells apart perfectly, so part of TOSCA's gain is that;
        SHREC'07's meshes are triangulated each anew, and gain too. The old 1e-3 is the named setting
        ``"hand_set"``.

    References
    ----------
    Roweis, S. T., Saul, L. K. "Nonlinear dimensionality reduction by locally linear embedding."
    Science 290(5500), 2323-2326 (2000).

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import icosphere
    >>> x = describe(icosphere(2), LLE(n_eigs=5), cache=False)
    >>> x.round(4).tolist()  # log(m_i / m_1)
    [0.0, 0.0, 0.0, 2.1485, 2.1485]
    """

    label = "LLE"
    reference = "Roweis, Saul 2000"
    #: the tuning grid (specdesc.evaluation.tuning): the regularization of the 1-ring fits (on a mesh the
    #: neighbours are the 1-ring; a point cloud's ``operator_params.n_neighbors`` can be added from the command line).
    #: mAP rose with reg over 1e-4..0.1 on TOSCA, SHREC'07 and the synthetic set (TOSCA 0.24 -> 0.91 normalized,
    #: 2026-12-20), so the grid reaches up to 1 and leaves out 1e-4, the dearest solve (a seventh of TOSCA's grid)
    search_space = {"operator_params.reg": [1e-3, 1e-2, 1e-1, 1.0], "normalize": [True, False]}
    named_settings = {"hand_set": {"operator_params": {"reg": 1e-3}}}  # the default before the tuning

    default_operator = "lle"
    n_eigs: int = 33
    normalize: bool = True

    def operator_defaults(self) -> dict:
        """``{"reg": 1.0}`` on the ``lle`` operator (unless ``operator_params`` sets ``reg``); nothing on others.

        Returns
        -------
        dict
            Operator parameter -> value.

        Examples
        --------
        >>> LLE().operator_defaults(), LLE(operator="graph").operator_defaults()
        ({'reg': 1.0}, {})
        >>> LLE(operator_params={"reg": 1e-3}).request().operator_params["reg"]  # the given one wins
        0.001
        """
        return {"reg": 1.0} if self.operator == "lle" else {}

    def values_are_eigenvalues(self) -> bool:
        """True without ``normalize`` (the values are the eigenvalues ``m_i``), False with it.

        Returns
        -------
        bool
            ``not normalize``.

        Examples
        --------
        >>> LLE().values_are_eigenvalues(), LLE(normalize=False).values_are_eigenvalues()
        (False, True)
        """
        return not self.normalize

    def compute(self, spectrum) -> np.ndarray:
        """The first ``n_eigs`` nonzero eigenvalues ``m_i`` of one spectrum, log-normalized with ``normalize``.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum holding at least ``n_eigs`` nonzero eigenvalues.

        Returns
        -------
        (n_eigs,) float64 array
            ``log(m_i) - log(m_1)`` (first entry 0) with ``normalize``, else a copy of the ``m_i``.

        Raises
        ------
        SpecdescError
            The spectrum holds too few nonzero eigenvalues, or (with ``normalize``) one that is not positive.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import icosphere
        >>> d = LLE(n_eigs=5)
        >>> s = compute_spectrum(icosphere(2), d.request().spec, n_nonzero=5, cache=False)
        >>> s.params["reg"]
        1.0
        >>> d.compute(s).round(4).tolist()
        [0.0, 0.0, 0.0, 2.1485, 2.1485]
        """
        m = spectrum.nonzero(self.n_eigs)
        return log_normalize(m) if self.normalize else m.copy()
