"""The shared eigen-backend, the Spectrum record and the on-disk spectrum cache."""

from .backend import SolveInfo, count_below, eigensolve
from .cache import SpectrumCache, default_cache_dir
from .compute import compute_spectrum
from .record import Spectrum

__all__ = ["Spectrum", "SpectrumCache", "SolveInfo", "compute_spectrum", "count_below", "default_cache_dir", "eigensolve"]
