"""Meshes: the immutable Mesh, file I/O, cleaning, and generated test shapes."""

from .core import Mesh
from .io import read_mesh, write_mesh

__all__ = ["Mesh", "read_mesh", "write_mesh"]
