"""Normalized Shape-DNA: Shape-DNA divided by its first nonzero eigenvalue (Bashiri et al.)."""

from __future__ import annotations

import numpy as np

from .base import Descriptor, check_choice, check_positive_int, register_descriptor
from .shapedna import normalize_evals


@register_descriptor("shapedna_normalized")
class ShapeDNANormalized(Descriptor):
    """Cotangent spectrum ``(l_1, ..., l_n) / l_1``: scale invariant, first entry 1.

    The variant the LESI paper adds to its SVM comparison (Table 2, "Shape-DNA (Normalized)"),
    suggested by Reuter et al. (2006): it isolates the effect of LESI's weighting scheme from
    that of its normalization. Equal to ``shapedna`` with ``normalize="first"``.

    Parameters
    ----------
    n_eigs : int, default 33
    mass : {"voronoi", "barycentric", "full"}, default "voronoi"

    References
    ----------
    Bashiri, F. S., et al. "An Application of Manifold Learning in Global Shape Descriptors",
    Section 4.3 (multi-class classification); Reuter et al. (2006).
    """

    operator = "cotangent"

    def __init__(self, n_eigs: int = 33, mass: str = "voronoi"):
        self.n_eigs = n_eigs
        self.mass = mass

    def check_params(self) -> None:
        check_positive_int(self, "n_eigs")
        check_choice(self, "mass", ("voronoi", "barycentric", "full"))

    def operator_params(self):
        return {"mass": self.mass}

    def n_eigs_required(self) -> int:
        return int(self.n_eigs)

    def compute(self, spectrum) -> np.ndarray:
        return normalize_evals(spectrum.nonzero(self.n_eigs), "first")
