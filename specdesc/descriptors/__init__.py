"""Descriptors: the registry and the built-ins, one file each."""

from .base import DESCRIPTORS, Descriptor, build_descriptor, descriptor_labels, register_descriptor
from . import cshapedna, diffusion_map, gps, heat_trace, hks, isomap, lesi, lle, shapedna, shapedna_normalized, sihks, wks  # noqa: F401
from .cshapedna import CShapeDNA
from .diffusion_map import DiffusionMap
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

__all__ = ["DESCRIPTORS", "Descriptor", "build_descriptor", "descriptor_labels", "register_descriptor",
           "CShapeDNA", "DiffusionMap", "GPS", "HKS", "HeatTrace", "Isomap", "LESI", "LLE", "SIHKS", "ShapeDNA", "ShapeDNANormalized", "WKS"]
