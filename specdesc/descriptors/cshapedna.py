"""cShape-DNA: a compact, scale-invariant Shape-DNA (Gao, Yu, Pang 2014)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from .base import Descriptor, check_positive_int, register_descriptor
from .shapedna import weyl_line


@register_descriptor("cshapedna")
class CShapeDNA(Descriptor):
    """Magnitudes of the DFT of the area-normalized spectrum with Weyl's line removed.

    With ``A`` the surface area and ``l_i`` the nonzero cotangent eigenvalues,

        s_i = A l_i - 4 pi i,   i = 1..n_eigs,

    removes the linear growth that Weyl's law predicts (``l_i ~ 4 pi i / A``), and the descriptor
    is ``|DFT(s)_j|`` for ``j = 0..n_coeffs-1``. ``A l_i`` is scale invariant, so is the result.
    On a solid (the ``volume`` operator, ``dim`` 3) the law is ``l_i ~ (6 pi^2 i / V)^(2/3)``, and
    ``s_i = V^(2/3) l_i - (6 pi^2 i)^(2/3)`` (:func:`~specdesc.descriptors.shapedna.weyl_line`).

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

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import icosphere
    >>> d = CShapeDNA(n_eigs=20, n_coeffs=5)
    >>> x = describe(icosphere(2), d, cache=False)
    >>> x.shape
    (5,)
    >>> mesh = icosphere(2)
    >>> bigger = mesh.with_verts(3.0 * mesh.verts)
    >>> bool(np.allclose(describe(bigger, d, cache=False), x))  # scale invariant
    True
    """

    label = "cShape-DNA"
    reference = "Bashiri et al. (after Reuter et al. 2006)"
    #: the tuning grid (specdesc.evaluation.tuning); a point with more coefficients than the DFT has is left out
    search_space = {"n_eigs": [34, 66, 100], "n_coeffs": [8, 17, 33, 50]}

    needs_area_mass = True
    n_eigs: int = 66
    n_coeffs: int = 33

    def check_params(self) -> None:
        """Refuse ``n_eigs`` below 2, and ``n_coeffs`` below 1 or above the ``n_eigs // 2 + 1`` that the DFT has.

        Raises
        ------
        SpecdescError
            ``n_eigs`` or ``n_coeffs`` is not an integer in its range.

        Examples
        --------
        >>> CShapeDNA(n_eigs=10, n_coeffs=6).check_params()  # a 10-point real DFT has 6 coefficients
        >>> try:
        ...     CShapeDNA(n_eigs=10, n_coeffs=7)
        ... except SpecdescError as exc:
        ...     print(exc)
        CShapeDNA: n_coeffs=7 exceeds the 6 distinct DFT coefficients of 10 eigenvalues
        """
        n = check_positive_int(self, "n_eigs", 2)
        c = check_positive_int(self, "n_coeffs")
        if c > n // 2 + 1:
            raise SpecdescError(f"CShapeDNA: n_coeffs={c} exceeds the {n // 2 + 1} distinct DFT coefficients of {n} eigenvalues")

    def n_features(self) -> int:
        """Length of the descriptor: ``n_coeffs``.

        Returns
        -------
        int
            ``n_coeffs``.

        Examples
        --------
        >>> CShapeDNA().n_features()
        33
        """
        return int(self.n_coeffs)

    def compute(self, spectrum) -> np.ndarray:
        """The magnitudes ``|DFT(A l_i - 4 pi i)_j|``, ``j = 0..n_coeffs-1``, of one spectrum.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum of an operator whose mass measures area, holding at least ``n_eigs`` nonzero
            eigenvalues; its ``area`` is the surface area ``A``.

        Returns
        -------
        (n_coeffs,) float64 array
            Nonnegative magnitudes of the unnormalized real DFT, coefficient 0 first.

        Raises
        ------
        SpecdescError
            The spectrum holds fewer than ``n_eigs`` nonzero eigenvalues.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import icosphere
        >>> d = CShapeDNA(n_eigs=20, n_coeffs=5)
        >>> s = compute_spectrum(icosphere(2), d.request().spec, n_nonzero=20, cache=False)
        >>> x = d.compute(s)
        >>> x.shape, bool((x >= 0).all())
        ((5,), True)
        >>> lam = s.nonzero(20)  # coefficient 0 is the sum of the residues of Weyl's line
        >>> bool(np.isclose(x[0], abs((s.area * lam - 4 * np.pi * np.arange(1, 21)).sum())))
        True
        """
        lam = spectrum.nonzero(self.n_eigs)
        dim = spectrum.dim
        s = spectrum.measure ** (2.0 / dim) * lam - weyl_line(len(lam), dim)
        return np.abs(np.fft.rfft(s))[: self.n_coeffs]
