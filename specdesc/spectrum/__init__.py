"""Spectra: requests and their grouping into solves, the eigen-backend, the Spectrum record, the cache.

``specdesc.compute_spectrum(mesh_or_path, operator, k=...)`` is the one-call entry point; the
submodules are importable in every standard form (``import specdesc.spectrum.backend as be``).
"""

from .backend import SolveInfo, count_below, eigensolve
from .cache import SpectrumCache, default_cache_dir
from .compute import compute_spectrum
from .record import Spectrum
from .request import ShapeRequest, SpectrumRequest, serve, solve_requests

__all__ = ["Spectrum", "SpectrumCache", "SpectrumRequest", "SolveInfo", "compute_spectrum", "count_below",
           "default_cache_dir", "eigensolve", "serve", "solve_requests", "ShapeRequest"]
