"""Mesh edits the transformations share: triangulating, and the clean-up after cutting a mesh."""

from __future__ import annotations

import numpy as np

from ..mesh.clean import largest_component as largest_piece  # noqa: F401  (the transformations' name)
from ..mesh.core import Mesh
def drop_unreferenced(mesh: Mesh) -> Mesh:
    """``mesh`` without the vertices no face uses (after faces were removed)."""
    used = mesh.referenced()
    return mesh if used.all() else mesh.submesh_vertices(used)[0]


def triangle_mesh(mesh: Mesh) -> Mesh:
    """``mesh`` as triangles (a polygon mesh fan-triangulated), for transformations that edit triangles."""
    if mesh.is_triangular:
        return mesh
    return Mesh._from_csr(mesh.verts, mesh.triangles.ravel(), np.arange(0, 3 * len(mesh.triangles) + 1, 3),
                          mesh.name)


def vertex_areas(tris: np.ndarray, areas: np.ndarray, n: int) -> np.ndarray:
    """(n,) a third of the area of every triangle at each of its vertices (the lumped mass)."""
    return np.bincount(tris.ravel(), weights=np.repeat(areas / 3, 3), minlength=n)

