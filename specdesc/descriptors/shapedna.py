"""Shape-DNA: the beginning of the Laplace-Beltrami spectrum (Reuter, Wolter, Peinecke 2006)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from ..errors import SpecdescError
from .base import Descriptor, register_descriptor

NORMALIZATIONS = ("none", "first", "area", "volume", "reweight")


def weyl_line(n: int, dim: int = 2) -> np.ndarray:
    """Weyl's law for the first ``n`` nonzero eigenvalues of a unit-measure manifold of dimension ``dim``.

    A surface of area ``A``: ``l_i ~ 4 pi i / A``; a solid of volume ``V``: ``l_i ~ (6 pi^2 i / V)^(2/3)``
    (the general law, ``(2 pi)^2 (i / (omega_d V))^(2/d)`` with ``omega_d`` the volume of the unit
    ``d``-ball). With the measure normalized to 1 (``l_i * A``, ``l_i * V^(2/3)``) these are the lines.

    Parameters
    ----------
    n : int
    dim : {2, 3}, default 2

    Returns
    -------
    (n,) float64 array
        ``4 pi i`` (dim 2) or ``(6 pi^2 i)^(2/3)`` (dim 3), for ``i = 1..n``.

    Raises
    ------
    SpecdescError
        Another dimension.

    References
    ----------
    .. [1] H. Weyl, "Das asymptotische Verteilungsgesetz der Eigenwerte linearer partieller
       Differentialgleichungen", Mathematische Annalen 71, 1912.

    Examples
    --------
    >>> weyl_line(3).round(3).tolist(), weyl_line(2, dim=3).round(3).tolist()
    ([12.566, 25.133, 37.699], [15.193, 24.117])
    """
    i = np.arange(1, int(n) + 1, dtype=np.float64)
    if dim == 2:
        return 4.0 * np.pi * i
    if dim == 3:
        return (6.0 * np.pi**2 * i) ** (2.0 / 3.0)
    raise SpecdescError(f"Weyl's law is written here for surfaces and solids (dim 2 or 3), not dim {dim}")


def normalize_evals(evals: np.ndarray, method: str = "none", *, area: float | None = None,
                    volume: float | None = None, dim: int = 2) -> np.ndarray:
    """Normalize nonzero eigenvalues ``evals`` (l_1, l_2, ...).

    ``none``: unchanged. ``first``: divided by l_1. ``area``: the spectrum of the same shape with unit
    measure: times the surface area (``dim`` 2) or times volume^(2/3) (``dim`` 3, a solid, where the
    measure is the volume). ``volume``: times volume^(2/3) (closed meshes, or solids).
    ``reweight``: LaPy's re-weighting by Weyl's growth, ``l_i / i`` on a surface and ``l_i / i^(2/3)``
    on a solid (so that the values stay of one order along the spectrum in both).

    Parameters
    ----------
    evals : (n,) float array
        Nonzero eigenvalues, ascending.
    method : {"none", "first", "area", "volume", "reweight"}, default "none"
    area : float, optional
        The surface's area (``area`` with ``dim`` 2).
    volume : float, optional
        The enclosed (or the solid's) volume (``volume``, and ``area`` with ``dim`` 3).
    dim : {2, 3}, default 2
        The operator's manifold dimension (:attr:`specdesc.spectrum.record.Spectrum.dim`).

    Returns
    -------
    (n,) float64 array

    Raises
    ------
    SpecdescError
        An unknown method, a first eigenvalue that is not positive, or no positive volume.

    Examples
    --------
    >>> import numpy as np
    >>> lam = np.array([2.0, 4.0, 9.0])
    >>> normalize_evals(lam, "reweight").tolist(), normalize_evals(lam, "area", volume=8.0, dim=3).round(9).tolist()
    ([2.0, 2.0, 3.0], [8.0, 16.0, 36.0])
    """
    lam = np.asarray(evals, dtype=np.float64)
    if method == "none":
        return lam.copy()
    if method == "first":
        if not lam[0] > 0:
            raise SpecdescError(f"cannot divide by the first eigenvalue {lam[0]:.3g}")
        return lam / lam[0]
    if method == "area" and dim == 2:
        return lam * float(area)
    if method == "volume" or method == "area":
        if volume is None or not np.isfinite(volume) or volume <= 0:
            raise SpecdescError("volume normalization needs a closed mesh with positive volume")
        return lam * float(volume) ** (2.0 / 3.0)
    if method == "reweight":
        return lam / np.arange(1, len(lam) + 1) ** (2.0 / dim)
    raise SpecdescError(f"unknown normalization {method!r}; choose one of {', '.join(NORMALIZATIONS)}")


@register_descriptor("shapedna")
class ShapeDNA(Descriptor):
    """The first ``n_eigs`` nonzero eigenvalues of the cotangent Laplace-Beltrami operator.

    Solves ``A x = lambda B x`` with A the cotangent stiffness and B a mass matrix (the operator's
    ``mass`` parameter: ``operator_params={"mass": "barycentric"}`` is LaPy's ``lump=True``), drops
    one zero eigenvalue per connected component. Raw eigenvalues scale as ``1/s^2`` under a uniform
    scaling by ``s``; the normalizations remove that. ``area`` and ``volume`` need an operator
    whose mass measures area, so they refuse ``graph``.

    Parameters
    ----------
    n_eigs : int, default 33
        Nonzero eigenvalues kept.
    normalize : {"none", "first", "area", "volume", "reweight"}, default "reweight"
        See :func:`normalize_evals`. Chosen by ``experiment=tuning`` (2026-12-20): TOSCA chose reweight
        with 100 eigenvalues and WESD, SHREC'07 reweight with 50 and WESD; reweight and WESD alone beat
        the old "none" and Euclidean on both (TOSCA mAP / FT 0.933 / 0.880 -> 1.000 / 0.998, SHREC'07
        0.333 / 0.310 -> 0.510 / 0.460), and reweight with the Euclidean distance too (TOSCA 1.000 /
        0.999, SHREC'07 0.440 / 0.407). ``l_i / i`` flattens Weyl's linear growth, so that every
        eigenvalue weighs alike in a distance; it keeps the scale, as the paper's raw spectrum does. The
        retrieval distance is the run's (``task.distance``; ``experiment=descriptors`` adds a WESD row).
        ``"paper"``, Bashiri et al.'s raw spectrum, is ``normalize="none"`` (``experiment=paper`` and
        the robustness benchmark use it).
    operator : str, default "cotangent"
    operator_params : dict, optional

    References
    ----------
    Reuter, M., Wolter, F.-E., Peinecke, N. "Laplace-Beltrami spectra as 'Shape-DNA' of surfaces
    and solids." Computer-Aided Design 38(4), 342-366 (2006).

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import icosphere
    >>> mesh = icosphere(2)
    >>> describe(mesh, ShapeDNA(n_eigs=5, normalize="none"), cache=False).round(4).tolist()
    [2.0, 2.0, 2.0, 5.8653, 5.8653]
    >>> describe(mesh, ShapeDNA(n_eigs=5), cache=False).round(4).tolist()  # the default: l_i / i
    [2.0, 1.0, 0.6667, 1.4663, 1.1731]
    """

    label = "Shape-DNA"
    reference = "Reuter, Wolter, Peinecke 2006"
    #: the tuning grid (specdesc.evaluation.tuning)
    search_space = {"n_eigs": [10, 20, 33, 50, 100], "normalize": ["none", "area", "reweight"],
                    "distance": ["euclidean", "wesd"]}
    named_settings = {"paper": {"normalize": "none"}}  # Bashiri et al.'s, the default before the tuning

    n_eigs: int = 33
    normalize: Literal[NORMALIZATIONS] = "reweight"

    @property
    def needs_area_mass(self) -> bool:
        """Whether the normalization needs an operator whose mass measures area: ``"area"`` or ``"volume"``."""
        return self.normalize in ("area", "volume")

    def values_are_eigenvalues(self) -> bool:
        """True: every normalization keeps positive multiples of the eigenvalues.

        Returns
        -------
        bool
            Always True.

        Examples
        --------
        >>> ShapeDNA(normalize="first").values_are_eigenvalues()
        True
        """
        return True

    def compute(self, spectrum) -> np.ndarray:
        """The first ``n_eigs`` nonzero eigenvalues of one spectrum, normalized by ``normalize``.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum holding at least ``n_eigs`` nonzero eigenvalues; its ``area`` and ``volume``
            serve the ``"area"`` and ``"volume"`` normalizations.

        Returns
        -------
        (n_eigs,) float64 array
            The eigenvalues as :func:`normalize_evals` makes them.

        Raises
        ------
        SpecdescError
            The spectrum holds too few nonzero eigenvalues, a ``"first"`` eigenvalue that is not positive,
            or (``"volume"``) no positive volume; the message names the spectrum's source.

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.mesh.shapes import icosphere
        >>> d = ShapeDNA(n_eigs=5, normalize="volume")
        >>> s = compute_spectrum(icosphere(2), d.request().spec, n_nonzero=5, cache=False)
        >>> d.compute(s).round(4).tolist()  # l_i V^(2/3)
        [5.0791, 5.0791, 5.0791, 14.8952, 14.8952]
        >>> mesh = icosphere(2)
        >>> holed = mesh.select_faces(np.arange(mesh.n_faces) > 0)  # one triangle removed: no volume
        >>> try:
        ...     d.compute(compute_spectrum(holed, d.request().spec, n_nonzero=5, cache=False))
        ... except SpecdescError as exc:
        ...     print(exc)
        icosphere2: volume normalization needs a closed mesh with positive volume
        """
        lam = spectrum.nonzero(self.n_eigs)
        try:
            return normalize_evals(lam, self.normalize, area=spectrum.area, volume=spectrum.volume,
                                   dim=spectrum.dim)
        except SpecdescError as exc:
            raise SpecdescError(exc.fault, spectrum.source) from None
