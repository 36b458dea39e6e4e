"""LESI: the Laplacian-Eigenmap scale-invariant descriptor (Bashiri et al.)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from .base import Descriptor, register_descriptor


def log_normalize(evals: np.ndarray) -> np.ndarray:
    """``log(l_i) - log(l_1)``: removes a uniform scale factor of the eigenvalues."""
    lam = np.asarray(evals, dtype=np.float64)
    if not (lam > 0).all():
        raise SpecdescError(f"log normalization needs positive eigenvalues; smallest is {lam.min():.3g}")
    return np.log(lam) - np.log(lam[0])


@register_descriptor("lesi")
class LESI(Descriptor):
    """Spectrum of the heat-kernel graph Laplacian of the mesh's 1-ring edges.

    The operator (``graph``) is ``L y = lambda D y`` with ``W_ij = exp(-|x_i - x_j|^2 / t)`` on
    mesh edges, ``t = 2 dmax^2`` (``dmax`` the longest edge), ``D = diag(W 1)``, ``L = D - W``. The
    descriptor drops one zero eigenvalue per connected component and keeps the next ``n_eigs``.

    Because ``t`` scales with ``dmax^2``, the weights and hence the raw spectrum are exactly
    invariant to uniform scaling; ``normalize=True`` additionally takes
    ``log(l_i) - log(l_1)`` (the paper's normalization; its first entry is always 0). On another
    operator (``operator="cotangent"``) the same normalization applies to that spectrum.

    Parameters
    ----------
    n_eigs : int, default 33
        Nonzero eigenvalues kept (the paper's ``d = 33``).
    normalize : bool, default True
        Log-normalize (the paper's LESI); False gives the raw spectrum.
    operator : str, default "graph"
    operator_params : dict, optional
        ``{"t": ...}`` overrides the heat-kernel width ``t`` (absolute, in squared length units).

    References
    ----------
    Bashiri, F. S., Rostami, R., Peissig, P., D'Souza, R. M., Yu, Z. "An Application of Manifold
    Learning in Global Shape Descriptors." (Method, Sections 3.1-3.3; Algorithm 1.)

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import icosphere
    >>> x = describe(icosphere(2), LESI(n_eigs=5), cache=False)
    >>> x.round(4).tolist()  # log(l_i / l_1): the first eigenvalue of the sphere's graph is threefold
    [0.0, 0.0, 0.0, 1.0729, 1.0729]
    """

    label = "LESI"
    reference = "Bashiri et al."
    #: the tuning grid (specdesc.evaluation.tuning): eigenvalues kept, and the heat kernel's width rule
    search_space = {"n_eigs": [10, 20, 33, 50, 66, 100], "operator_params.t_rule": ["dmax", "median"]}

    default_operator = "graph"
    n_eigs: int = 33
    normalize: bool = True

    def values_are_eigenvalues(self) -> bool:
        """True without ``normalize`` (the values are the raw eigenvalues), False with it.

        Returns
        -------
        bool
            ``not normalize``.

        Examples
        --------
        >>> LESI().values_are_eigenvalues(), LESI(normalize=False).values_are_eigenvalues()
        (False, True)
        """
        return not self.normalize

    def compute(self, spectrum) -> np.ndarray:
        """The first ``n_eigs`` nonzero eigenvalues of one spectrum, log-normalized with ``normalize``.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum holding at least ``n_eigs`` nonzero eigenvalues.

        Returns
        -------
        (n_eigs,) float64 array
            ``log(l_i) - log(l_1)`` (first entry 0) with ``normalize``, else a copy of the ``l_i``.

        Raises
        ------
        SpecdescError
            The spectrum holds too few nonzero eigenvalues, or (with ``normalize``) one that is not positive.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import icosphere
        >>> d = LESI(n_eigs=5, normalize=False)
        >>> s = compute_spectrum(icosphere(2), d.request().spec, n_nonzero=5, cache=False)
        >>> d.compute(s).round(4).tolist()
        [0.0444, 0.0444, 0.0444, 0.1299, 0.1299]
        """
        lam = spectrum.nonzero(self.n_eigs)
        return log_normalize(lam) if self.normalize else lam.copy()
