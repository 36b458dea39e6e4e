"""Descriptors: the registry and the built-ins, one file each (every module of this package is
imported; each registers itself with :func:`register_descriptor`, as a plugin of another package does)."""

from .._plugins import import_submodules
from .base import DESCRIPTORS, Descriptor, build_descriptor, descriptor_labels, register_descriptor, setting_params

import_submodules(__name__, __path__)
from .bof import BoF, SSBoF
from .cshapedna import CShapeDNA
from .diffusion_map import DiffusionMap
from .fitted import FittedDescriptor
from .gps import GPS
from .heat_trace import HeatTrace
from .hks import HKS
from .isomap import Isomap
from .lesi import LESI
from .lle import LLE
from .shapedna import ShapeDNA
from .shapedna_normalized import ShapeDNANormalized
from .sihks import SIHKS
from .wks import WKS

__all__ = ["DESCRIPTORS", "Descriptor", "build_descriptor", "descriptor_labels", "register_descriptor", "setting_params",
           "BoF", "CShapeDNA", "DiffusionMap", "FittedDescriptor", "SSBoF", "GPS", "HKS", "HeatTrace", "Isomap", "LESI", "LLE", "SIHKS", "ShapeDNA", "ShapeDNANormalized", "WKS"]
