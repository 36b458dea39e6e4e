"""Shapes: the immutable Mesh and PointCloud, file I/O, cleaning, sampling, and generated test shapes."""

from .core import Mesh
from .io import read_mesh, read_shape, write_mesh, write_points, write_shape
from .pointcloud import PointCloud
from .sampling import sample_points

__all__ = ["Mesh", "PointCloud", "read_mesh", "read_shape", "sample_points", "write_mesh", "write_points",
           "write_shape"]
