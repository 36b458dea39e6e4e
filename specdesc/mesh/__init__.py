"""Shapes: the immutable Mesh, PointCloud and TetMesh (a solid), file I/O, cleaning, sampling, the enclosed
solid's tetrahedralization, and generated test shapes."""

from .core import Mesh
from .io import read_mesh, read_shape, write_mesh, write_points, write_shape
from .pointcloud import PointCloud
from .sampling import sample_points
from .tetmesh import TetMesh, read_tetmesh, write_tetmesh
from .tetrahedralize import tetrahedralize

__all__ = ["Mesh", "PointCloud", "TetMesh", "read_mesh", "read_shape", "read_tetmesh", "sample_points",
           "tetrahedralize", "write_mesh", "write_points", "write_shape", "write_tetmesh"]
