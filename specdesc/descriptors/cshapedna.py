"""cShape-DNA: a compact, scale-invariant Shape-DNA (Gao, Yu, Pang 2014)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from .base import Descriptor, check_positive_int, register_descriptor


@register_descriptor("cshapedna")
class CShapeDNA(Descriptor):
    """Magnitudes of the DFT of the area-normalized spectrum with Weyl's line removed.

    With ``A`` the surface area and ``l_i`` the nonzero cotangent eigenvalues,

        s_i = A l_i - 4 pi i,   i = 1..n_eigs,

    removes the linear growth that Weyl's law predicts (``l_i ~ 4 pi i / A``), and the descriptor
    is ``|DFT(s)_j|`` for ``j = 0..n_coeffs-1``. ``A l_i`` is scale invariant, so is the result.

    Choices made here where the paper leaves room: the DFT is the plain unnormalized one
    (``numpy.fft.rfft``) over ``i = 1..n_eigs``; coefficient 0 (the sum of ``s``) is kept; the
    defaults ``n_eigs=66, n_coeffs=33`` give a 33-dimensional descriptor, the size used for every
    descriptor in the LESI paper, from the 34 distinct coefficients of a 66-point real DFT.

    The eigenvalues must follow Weyl's law, so the operator's mass must measure area (cotangent or
    robust; the graph operator is refused).

    Parameters
    ----------
    n_eigs : int, default 66
        Nonzero eigenvalues used.
    n_coeffs : int, default 33
        DFT magnitudes kept; at most ``n_eigs // 2 + 1``.
    operator : str, default "cotangent"
    operator_params : dict, optional

    References
    ----------
    Gao, Z., Yu, Z., Pang, X. "A compact shape descriptor for triangular surface meshes."
    Computer-Aided Design 53, 62-69 (2014).
    """

    label = "cShape-DNA"
    reference = "Bashiri et al. (after Reuter et al. 2006)"
    #: the tuning grid (specdesc.evaluation.tuning); a point with more coefficients than the DFT has is left out
    search_space = {"n_eigs": [34, 66, 100], "n_coeffs": [8, 17, 33, 50]}

    needs_area_mass = True
    n_eigs: int = 66
    n_coeffs: int = 33

    def check_params(self) -> None:
        n = check_positive_int(self, "n_eigs", 2)
        c = check_positive_int(self, "n_coeffs")
        if c > n // 2 + 1:
            raise SpecdescError(f"CShapeDNA: n_coeffs={c} exceeds the {n // 2 + 1} distinct DFT coefficients of {n} eigenvalues")

    def n_features(self) -> int:
        return int(self.n_coeffs)

    def compute(self, spectrum) -> np.ndarray:
        lam = spectrum.nonzero(self.n_eigs)
        s = spectrum.area * lam - 4.0 * np.pi * np.arange(1, len(lam) + 1)
        return np.abs(np.fft.rfft(s))[: self.n_coeffs]
