"""Descriptors: the registry and the built-ins, one file each."""

from .base import DESCRIPTORS, Descriptor, build_descriptor, descriptor_labels, register_descriptor
from . import cshapedna, gps, lesi, shapedna, shapedna_normalized  # noqa: F401  (registration)
from .cshapedna import CShapeDNA
from .gps import GPS
from .lesi import LESI
from .shapedna import ShapeDNA
from .shapedna_normalized import ShapeDNANormalized

__all__ = ["DESCRIPTORS", "Descriptor", "build_descriptor", "descriptor_labels", "register_descriptor",
           "CShapeDNA", "GPS", "LESI", "ShapeDNA", "ShapeDNANormalized"]
