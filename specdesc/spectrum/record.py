"""The Spectrum record: what descriptors are computed from."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import SpecdescError


@dataclass(frozen=True, eq=False)
class Spectrum:
    """Eigenvalues (and optionally eigenvectors) of one operator on one (cleaned) mesh.

    Attributes
    ----------
    evals : (k,) float64
        Ascending; the first ``n_components`` are exactly 0 (one zero mode per component).
    evecs : (n_verts, k) float64 or None
        B-orthonormal eigenvectors, when asked for.
    mass : (n_verts,) float64
        Row sums of the mass matrix B (its diagonal for a lumped mass; the degrees for the graph).
    n_components : int
        Connected components of the cleaned mesh.
    area : float
        Surface area of the cleaned mesh.
    volume : float
        Enclosed volume when the cleaned mesh is closed, else NaN.
    n_verts : int
        Vertices of the cleaned mesh (the size of the eigenproblem).
    operator : str
    params : dict
        The operator's parameters, defaults filled in.
    source : str or None
        The mesh's name.
    cleaning : dict
        The cleaning report (:meth:`specdesc.mesh.clean.CleanReport.as_dict`).
    """

    evals: np.ndarray
    evecs: np.ndarray | None
    mass: np.ndarray
    n_components: int
    area: float
    volume: float
    n_verts: int
    operator: str
    params: dict[str, Any] = field(default_factory=dict)
    source: str | None = None
    cleaning: dict[str, Any] = field(default_factory=dict)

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

    def nonzero_vectors(self, n: int) -> np.ndarray:
        """(n_verts, n) eigenvectors of the first ``n`` nonzero eigenvalues."""
        if self.evecs is None:
            raise SpecdescError("spectrum was computed without eigenvectors (vectors=True)", self.source)
        self.nonzero(n)
        return self.evecs[:, self.n_components : self.n_components + n]

    def truncated(self, k: int, vectors: bool) -> "Spectrum":
        """The same spectrum with only its first ``k`` eigenpairs (eigenvectors dropped unless asked)."""
        from dataclasses import replace

        ev = None
        if vectors:
            if self.evecs is None:
                raise SpecdescError("spectrum was computed without eigenvectors", self.source)
            ev = self.evecs[:, :k]
        return replace(self, evals=self.evals[:k], evecs=ev)

    def __repr__(self) -> str:
        vec = "with" if self.evecs is not None else "without"
        return (f"Spectrum({self.operator}, k={self.k}, n_components={self.n_components}, "
                f"n_verts={self.n_verts}, {vec} vectors, source={self.source!r})")
