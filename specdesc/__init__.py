"""specdesc: spectral global shape descriptors on one eigen-backend.

Quick start::

    import specdesc
    x = specdesc.describe("cat0.off", "lesi")                 # (33,) LESI descriptor
    s = specdesc.spectrum("cat0.off", "cotangent", k=35)      # Spectrum record
    specdesc.DESCRIPTORS.names()                              # registered descriptors
"""

from .api import build_descriptor, describe, describe_many, spectrum
from .descriptors import DESCRIPTORS, Descriptor, register_descriptor
from .errors import SpecdescError
from .mesh import Mesh, read_mesh, write_mesh
from .mesh.clean import CleanReport, clean_mesh
from .operators import OPERATORS, register_operator
from .spectrum import Spectrum, SpectrumCache, compute_spectrum, eigensolve

__version__ = "0.1.0"

__all__ = [
    "CleanReport", "DESCRIPTORS", "Descriptor", "Mesh", "OPERATORS", "SpecdescError", "Spectrum",
    "SpectrumCache", "build_descriptor", "clean_mesh", "compute_spectrum", "describe", "describe_many",
    "eigensolve", "read_mesh", "register_descriptor", "register_operator", "spectrum", "write_mesh",
]
