"""The Spectrum record: what descriptors are computed from."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import SpecdescError


@dataclass(frozen=True, eq=False)
class Spectrum:
    """Eigenvalues (and optionally eigenvectors) of one operator on one (cleaned) mesh or point cloud.

    Made by :func:`~specdesc.compute_spectrum` (or read back from a :class:`~specdesc.SpectrumCache`);
    frozen. The constructor's parameters are its attributes.

    Parameters
    ----------
    evals : (k,) float64 array
        Ascending; the first ``n_components`` are exactly 0 (one zero mode per component).
    evecs : (n_verts, kv) float64 array or None
        B-orthonormal eigenvectors of the first ``kv <= k`` eigenvalues, when asked for.
    mass : (n_verts,) float64 array, or None
        Row sums of the mass matrix B (its diagonal for a lumped mass; the degrees for the graph). None
        for a spectrum read from an eigenvalues-only cache entry (a transformed shape's): the descriptors
        that read the mass read eigenvectors too, which such an entry does not hold.
    n_components : int
        Connected components of the cleaned mesh (of a point cloud: of the operator's graph).
    area : float
        Surface area of the cleaned mesh; of a point cloud, the sum of an area mass (NaN for the
        graph operator's degrees).
    volume : float
        Enclosed volume when the cleaned mesh is closed, else NaN (always for a point cloud).
    n_verts : int
        Vertices of the cleaned mesh, points of the cleaned cloud (the size of the eigenproblem).
    operator : str
        The registered operator's name ("cotangent", "graph", ...).
    params : dict, optional
        The operator's parameters for this kind of shape, defaults filled in.
    source : str or None, optional
        The mesh's name.
    cleaning : dict, optional
        The cleaning report (:meth:`specdesc.mesh.clean.CleanReport.as_dict`).
    area_mass : bool, default True
        Whether the operator's mass measures area (its eigenvalues scale as 1/length^2), so that a
        descriptor can put them on a scale-free footing without asking the registry.
    dim : int, default 2
        The dimension of the manifold the operator discretizes: 2 (a surface; the mass sums to
        ``area``) or 3 (the ``volume`` operator's solid; the mass sums to ``volume``, and ``evecs``
        and ``mass`` are on the tetrahedral mesh's vertices). See :attr:`measure`.

    Examples
    --------
    >>> import specdesc
    >>> from specdesc.mesh.shapes import icosphere
    >>> s = specdesc.compute_spectrum(icosphere(1), "cotangent", k=5, vectors=True, cache=False)
    >>> s
    Spectrum(cotangent, k=5, n_vectors=5, n_components=1, n_verts=42, source='icosphere1')
    >>> [round(float(x), 4) for x in s.evals], s.evecs.shape, s.mass.shape
    ([0.0, 2.0, 2.0, 2.0, 5.488], (42, 5), (42,))
    >>> round(s.area, 4), s.params, s.area_mass
    (11.6659, {'mass': 'voronoi'}, True)
    """

    evals: np.ndarray
    evecs: np.ndarray | None
    mass: np.ndarray | None
    n_components: int
    area: float
    volume: float
    n_verts: int
    operator: str
    params: dict[str, Any] = field(default_factory=dict)
    source: str | None = None
    cleaning: dict[str, Any] = field(default_factory=dict)
    area_mass: bool = True
    dim: int = 2

    @property
    def measure(self) -> float:
        """The size that normalizes the eigenvalues: the area of a surface (``dim`` 2), the volume of a
        solid (``dim`` 3)."""
        return float(self.volume if self.dim == 3 else self.area)

    @property
    def k(self) -> int:
        """Number of eigenvalues held, zero modes included."""
        return int(len(self.evals))

    @property
    def n_nonzero(self) -> int:
        """Number of eigenvalues held after the ``n_components`` zero modes."""
        return self.k - self.n_components

    def nonzero(self, n: int | None = None) -> np.ndarray:
        """The first ``n`` (default: all held) eigenvalues after the zero modes.

        Parameters
        ----------
        n : int, optional
            How many; at most :attr:`n_nonzero`. Default: all held.

        Returns
        -------
        (n,) float64 array
            A view of :attr:`evals` past the zero modes.

        Raises
        ------
        SpecdescError
            ``n`` is more than the spectrum holds.

        Examples
        --------
        >>> import specdesc
        >>> from specdesc.mesh.shapes import icosphere
        >>> s = specdesc.compute_spectrum(icosphere(1), k=5, cache=False)
        >>> s.n_nonzero, [round(float(x), 4) for x in s.nonzero(2)], s.nonzero().shape
        (4, [2.0, 2.0], (4,))
        >>> try:
        ...     s.nonzero(10)
        ... except SpecdescError as e:
        ...     print(e)
        icosphere1: spectrum holds 4 nonzero eigenvalues, 10 asked; compute it with more
        """
        ev = self.evals[self.n_components :]
        if n is None:
            return ev
        if n > len(ev):
            raise SpecdescError(
                f"spectrum holds {len(ev)} nonzero eigenvalues, {n} asked; compute it with more", self.source
            )
        return ev[:n]

    @property
    def n_vectors(self) -> int:
        """Eigenvectors held, zero modes included (0 when none)."""
        return 0 if self.evecs is None else int(self.evecs.shape[1])

    def nonzero_vectors(self, n: int) -> np.ndarray:
        """(n_verts, n) eigenvectors of the first ``n`` nonzero eigenvalues.

        Parameters
        ----------
        n : int
            How many; at most :attr:`n_vectors` ``- n_components``.

        Returns
        -------
        (n_verts, n) float64 array
            A view of the columns of :attr:`evecs` past the zero modes'.

        Raises
        ------
        SpecdescError
            The spectrum holds no eigenvectors, or fewer than ``n`` past the zero modes.

        Examples
        --------
        >>> import specdesc
        >>> from specdesc.mesh.shapes import icosphere
        >>> s = specdesc.compute_spectrum(icosphere(1), k=5, vectors=3, cache=False)
        >>> s.n_vectors, s.nonzero_vectors(2).shape
        (4, (42, 2))
        >>> try:
        ...     s.nonzero_vectors(4)
        ... except SpecdescError as e:
        ...     print(e)
        icosphere1: spectrum holds 3 nonzero eigenvectors, 4 asked
        """
        if self.evecs is None:
            raise SpecdescError("spectrum was computed without eigenvectors (vectors=True)", self.source)
        if self.n_components + n > self.n_vectors:
            raise SpecdescError(
                f"spectrum holds {self.n_vectors - self.n_components} nonzero eigenvectors, {n} asked", self.source
            )
        return self.evecs[:, self.n_components : self.n_components + n]

    def __repr__(self) -> str:
        return (f"Spectrum({self.operator}, k={self.k}, n_vectors={self.n_vectors}, "
                f"n_components={self.n_components}, n_verts={self.n_verts}, source={self.source!r})")


def wanted(n_components: int, k: int | None, n_nonzero: int | None, vectors: bool | int) -> tuple[int, int]:
    """(eigenvalues, eigenvectors) to hold, zero modes included, for a request.

    ``k`` counts all eigenvalues, ``n_nonzero`` those after the ``n_components`` zero modes;
    ``vectors`` is False (none), True (one per eigenvalue) or a count of nonzero eigenvectors.
    """
    want_k = int(k) if k is not None else n_components + int(n_nonzero)
    if vectors is True:
        want_v = want_k
    elif vectors is False or vectors is None or int(vectors) == 0:
        want_v = 0
    else:
        want_v = min(want_k, n_components + int(vectors))
    return want_k, want_v
