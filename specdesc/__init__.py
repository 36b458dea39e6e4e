"""specdesc: spectral global shape descriptors on one eigen-backend.

Quick start::

    import specdesc
    x = specdesc.describe("cat0.off", "lesi")                        # (33,) LESI descriptor
    x = specdesc.describe("cat0.off", "shapedna", operator="robust")  # any descriptor on any Laplacian
    pc = specdesc.sample_points(specdesc.read_mesh("cat0.off"), 5000, seed=0)
    x = specdesc.describe(pc, "lesi")                                # point clouds: kNN graph
    s = specdesc.compute_spectrum("cat0.off", "cotangent", k=35)     # Spectrum record
    specdesc.DESCRIPTORS.names()                                     # registered descriptors
"""

from ._plugins import load_plugins
from .api import describe, describe_many, signature
from .descriptors import DESCRIPTORS, Descriptor, build_descriptor, register_descriptor
from .errors import SpecdescError
from .mesh import Mesh, PointCloud, read_mesh, read_shape, sample_points, write_mesh, write_shape
from .mesh.clean import CleanReport, clean_mesh, clean_points, largest_component
from .operators import OPERATORS, register_operator
from .pipeline import fit_descriptor
from .spectrum import Spectrum, SpectrumCache, SpectrumRequest, compute_spectrum, eigensolve

__version__ = "0.1.0"

__all__ = [
    "CleanReport", "DESCRIPTORS", "Descriptor", "Mesh", "OPERATORS", "PointCloud", "SpecdescError", "Spectrum",
    "SpectrumCache", "SpectrumRequest", "build_descriptor", "clean_mesh", "clean_points", "compute_spectrum",
    "describe", "describe_many", "eigensolve", "fit_descriptor", "largest_component", "load_plugins", "read_mesh", "read_shape", "register_descriptor",
    "register_operator", "sample_points", "signature", "write_mesh", "write_shape",
]
