"""Random uniform scaling (the LESI paper's scale-invariance test, and SHREC'10's at five strengths)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh
from .base import Strength, at_strength, register_perturbation

PAPER_FACTORS = (0.5, 0.875, 1.25, 1.625, 2.0)
#: strength 1..5 -> the factor ``f``: the shape is multiplied by ``f`` or by ``1 / f`` (a coin per shape)
STRENGTH_FACTORS = (1.25, 1.5, 2.0, 3.0, 4.0)


def describe_scale(settings: list[dict]) -> str:
    """The paper's random scaling in words (a report caption)."""
    return "a random scale factor per shape from {" + ", ".join(f"{f:g}" for f in settings[0]["factors"]) + "}"


@register_perturbation("scale", label="scale", strengths="f = 1.25, 1.5, 2, 3, 4, or 1/f", describe=describe_scale,
                       tag=lambda params: "random scale" if "strength" not in params else f"scale {params['strength']}")
def scale(mesh: Mesh, *, factors=PAPER_FACTORS, strength: Strength | None = None, seed: int = 0) -> Mesh:
    """Multiply the shape (about its centroid) by a factor drawn uniformly from ``factors``.

    Parameters
    ----------
    mesh : Mesh
    factors : sequence of float, default (0.5, 0.875, 1.25, 1.625, 2)
    strength : {1, 2, 3, 4, 5}, optional
        Given, it replaces ``factors``: the shape is scaled by ``f`` or ``1 / f`` (seeded coin) with
        ``f`` = 1.25, 1.5, 2, 3, 4.
    seed : int
    """
    if strength is not None:
        f = at_strength("scale", STRENGTH_FACTORS, strength)
        factors = (f, 1.0 / f)
    f = np.asarray(list(factors), dtype=np.float64)
    if f.size == 0 or not (f > 0).all():
        raise SpecdescError(f"scale factors must be positive, got {list(factors)}")
    s = float(np.random.default_rng(seed).choice(f))
    c = mesh.verts.mean(axis=0)
    return mesh.with_verts(c + s * (mesh.verts - c))
