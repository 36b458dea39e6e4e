"""Normalized Shape-DNA: Shape-DNA divided by its first nonzero eigenvalue (Bashiri et al.)."""

from __future__ import annotations

import numpy as np

from .base import Descriptor, register_descriptor
from .shapedna import normalize_evals


@register_descriptor("shapedna_normalized")
class ShapeDNANormalized(Descriptor):
    """Cotangent spectrum ``(l_1, ..., l_n) / l_1``: scale invariant, first entry 1.

    The variant the LESI paper adds to its SVM comparison (Table 2, "Shape-DNA (Normalized)"),
    suggested by Reuter et al. (2006): it isolates the effect of LESI's weighting scheme from
    that of its normalization. Equal to ``shapedna`` with ``normalize="first"``.

    Parameters
    ----------
    n_eigs : int, default 10
        Chosen by ``experiment=tuning`` (2026-12-20), where both transfer directions agree: mAP by
        n_eigs in {10, 20, 33, 50, 100} picks 10 on TOSCA and on SHREC'07 (TOSCA mAP / FT 0.767 /
        0.677 at 33 -> 0.844 / 0.777; SHREC'07 0.357 / 0.324 -> 0.455 / 0.424): the higher
        eigenvalues over the first vary more within a class than between classes. The paper's 33 is
        the named setting ``"paper"`` (``experiment=paper`` and the robustness benchmark use it).
    operator : str, default "cotangent"
    operator_params : dict, optional

    References
    ----------
    Bashiri, F. S., et al. "An Application of Manifold Learning in Global Shape Descriptors",
    Section 4.3 (multi-class classification); Reuter et al. (2006).

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import icosphere, torus
    >>> describe(icosphere(2), ShapeDNANormalized(n_eigs=5), cache=False).round(4).tolist()
    [1.0, 1.0, 1.0, 2.9326, 2.9326]
    >>> describe(torus(16, 8), ShapeDNANormalized(n_eigs=5), cache=False).round(4).tolist()
    [1.0, 1.0, 3.508, 3.508, 6.6991]
    """

    label = "Shape-DNA (normalized)"
    reference = "Reuter, Wolter, Peinecke 2006; Bashiri et al."
    #: the tuning grid (specdesc.evaluation.tuning)
    search_space = {"n_eigs": [10, 20, 33, 50, 100], "distance": ["euclidean", "wesd"]}

    named_settings = {"paper": {"n_eigs": 33}}  # Bashiri et al.'s, the default before the tuning

    n_eigs: int = 10

    def values_are_eigenvalues(self) -> bool:
        """True: the values are the eigenvalues times ``1 / l_1``.

        Returns
        -------
        bool
            Always True.

        Examples
        --------
        >>> ShapeDNANormalized().values_are_eigenvalues()
        True
        """
        return True

    def compute(self, spectrum) -> np.ndarray:
        """``(l_1, ..., l_n_eigs) / l_1`` of one spectrum.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum holding at least ``n_eigs`` nonzero eigenvalues.

        Returns
        -------
        (n_eigs,) float64 array
            The first entry is 1.

        Raises
        ------
        SpecdescError
            The spectrum holds too few nonzero eigenvalues, or a first one that is not positive.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import icosphere
        >>> d = ShapeDNANormalized(n_eigs=5)
        >>> s = compute_spectrum(icosphere(2), d.request().spec, n_nonzero=5, cache=False)
        >>> d.compute(s).round(4).tolist()
        [1.0, 1.0, 1.0, 2.9326, 2.9326]
        """
        return normalize_evals(spectrum.nonzero(self.n_eigs), "first")
