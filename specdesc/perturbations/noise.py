"""Noise along vertex normals (Liu et al. 2011, as the LESI paper's robustness test uses it)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh, vertex_normals
from . import register_perturbation


@register_perturbation("noise")
def noise(mesh: Mesh, *, level: float = 0.01, seed: int = 0) -> Mesh:
    """Move every vertex along its area-weighted normal by ``U(-L, L) * diag``.

    Parameters
    ----------
    mesh : Mesh
    level : float, default 0.01
        ``L``, a fraction of the bounding-box diagonal (the paper: 0.005, 0.01, 0.02).
    seed : int
    """
    if not level >= 0:
        raise SpecdescError(f"noise level must be non-negative, got {level}")
    rng = np.random.default_rng(seed)
    d = rng.uniform(-level, level, mesh.n_verts) * mesh.bbox_diagonal
    out = mesh.with_verts(mesh.verts + d[:, None] * vertex_normals(mesh))
    return out.renamed(mesh.name)
