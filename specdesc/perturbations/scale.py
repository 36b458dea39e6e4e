"""Random uniform scaling (the LESI paper's scale-invariance test)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh
from . import register_perturbation

PAPER_FACTORS = (0.5, 0.875, 1.25, 1.625, 2.0)


@register_perturbation("scale")
def scale(mesh: Mesh, *, factors=PAPER_FACTORS, seed: int = 0) -> Mesh:
    """Multiply the shape (about its centroid) by a factor drawn uniformly from ``factors``.

    Parameters
    ----------
    mesh : Mesh
    factors : sequence of float, default (0.5, 0.875, 1.25, 1.625, 2)
    seed : int
    """
    f = np.asarray(list(factors), dtype=np.float64)
    if f.size == 0 or not (f > 0).all():
        raise SpecdescError(f"scale factors must be positive, got {list(factors)}")
    s = float(np.random.default_rng(seed).choice(f))
    c = mesh.verts.mean(axis=0)
    return mesh.with_verts(c + s * (mesh.verts - c))
