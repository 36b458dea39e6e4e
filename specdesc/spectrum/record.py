"""The Spectrum record: what descriptors are computed from."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import SpecdescError


@dataclass(frozen=True, eq=False)
class Spectrum:
    """Eigenvalues (and optionally eigenvectors) of one operator on one (cleaned) mesh or point cloud.

    Attributes
    ----------
    evals : (k,) float64
        Ascending; the first ``n_components`` are exactly 0 (one zero mode per component).
    evecs : (n_verts, kv) float64 or None
        B-orthonormal eigenvectors of the first ``kv <= k`` eigenvalues, when asked for.
    mass : (n_verts,) float64, or None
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
    params : dict
        The operator's parameters for this kind of shape, defaults filled in.
    source : str or None
        The mesh's name.
    cleaning : dict
        The cleaning report (:meth:`specdesc.mesh.clean.CleanReport.as_dict`).
    area_mass : bool
        Whether the operator's mass measures area (its eigenvalues scale as 1/length^2), so that a
        descriptor can put them on a scale-free footing without asking the registry.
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

    @property
    def k(self) -> int:
        """Number of eigenvalues held, zero modes included."""
        return int(len(self.evals))

    @property
    def n_nonzero(self) -> int:
        return self.k - self.n_components

    def nonzero(self, n: int | None = None) -> np.ndarray:
        """The first ``n`` (default: all held) eigenvalues after the zero modes."""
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
        """(n_verts, n) eigenvectors of the first ``n`` nonzero eigenvalues."""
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
