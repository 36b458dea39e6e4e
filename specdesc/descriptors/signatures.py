"""Pointwise signatures made global: the step HKS, WKS and SI-HKS share.

A :class:`PointSignature` computes a per-point signature, ``(n_points, n_values)`` on the shape's
vertices or points (:meth:`~PointSignature.pointwise`, public through :func:`specdesc.signature` for
plotting on the surface or for pointwise uses), and is made a global descriptor by the
mass-weighted quantiles of each column over the surface (and, with ``summary_mean``, its mean):
``n_values * (len(quantiles) + summary_mean)`` values, column-major. The mass is the operator's
(vertex areas on a mesh), so the summary does not depend on how finely a region is sampled.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from .base import Descriptor
from .kernels import surface_summary


class PointSignature(Descriptor):
    """Base class of pointwise signatures: a subclass declares ``quantiles`` among its parameters and
    implements :meth:`pointwise` and :meth:`n_values`; :meth:`compute` is the global summary."""

    abstract = True  # not a descriptor itself: no constructor is made for it
    needs_vectors = True
    #: also keep each column's mass-weighted mean (SI-HKS)
    summary_mean: ClassVar[bool] = False

    def n_values(self) -> int:
        """Columns of :meth:`pointwise` (times, energies, frequencies)."""
        raise NotImplementedError

    def pointwise(self, spectrum) -> np.ndarray:
        """(n_points, n_values) float64: the signature at every vertex (point) of the spectrum's shape."""
        raise NotImplementedError

    def n_features(self) -> int:
        """The global descriptor's length: ``n_values() * (len(quantiles) + summary_mean)``.

        Returns
        -------
        int

        Examples
        --------
        >>> from specdesc.descriptors import HKS
        >>> d = HKS(n_times=4, quantiles=(0.25, 0.5, 0.75))
        >>> d.n_features() == d.n_values() * 3
        True
        """
        return int(self.n_values()) * (len(self.quantiles) + int(self.summary_mean))

    def compute(self, spectrum) -> np.ndarray:
        """The mass-weighted quantiles (and, with ``summary_mean``, the mean) of every column of
        :meth:`pointwise` over the shape, column-major.

        Parameters
        ----------
        spectrum : Spectrum
            With eigenvectors (this descriptor's request asks for them) and the operator's mass.

        Returns
        -------
        (n_features(),) float64 array

        Examples
        --------
        >>> from specdesc import compute_spectrum
        >>> from specdesc.descriptors import HKS
        >>> from specdesc.mesh.shapes import blob
        >>> d = HKS(n_times=4, quantiles=(0.5,), n_eigs=20)
        >>> spec = compute_spectrum(blob(2), "cotangent", k=21, vectors=True, cache=False)
        >>> d.compute(spec).shape
        (4,)
        """
        return surface_summary(self.pointwise(spectrum), spectrum.mass, self.quantiles, mean=self.summary_mean)
