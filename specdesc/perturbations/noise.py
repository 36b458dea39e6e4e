"""Noise along vertex normals (Liu et al. 2011, as the LESI paper's robustness test uses it), and
shot noise: a few vertices moved far (SHREC'10)."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh, vertex_normals
from .base import Strength, at_strength, register_perturbation

#: strength 1..5 -> ``level`` (fraction of the bounding-box diagonal); the paper's 0.005, 0.01, 0.02 among them
NOISE_LEVELS = (0.001, 0.0025, 0.005, 0.01, 0.02)
#: strength 1..5 -> the fraction of vertices shot noise moves
SHOT_FRACTIONS = (0.002, 0.005, 0.01, 0.02, 0.05)


def describe_noise(settings: list[dict]) -> str:
    """The paper's noise levels in words (a report caption)."""
    return "noise along normals (rows: levels " + ", ".join(f"{100 * s['level']:g}%" for s in settings) + ")"


@register_perturbation("noise", label="noise", strengths="L = 0.1%, 0.25%, 0.5%, 1%, 2% of the bounding-box diagonal, along the normals", describe=describe_noise)
def noise(mesh: Mesh, *, level: float | None = None, strength: Strength = 4, seed: int = 0) -> Mesh:
    """Move every vertex along its area-weighted normal by ``U(-L, L) * diag``.

    Parameters
    ----------
    mesh : Mesh
    level : float, optional
        ``L``, a fraction of the bounding-box diagonal (the paper: 0.005, 0.01, 0.02). Given, it
        replaces ``strength``'s.
    strength : {1, 2, 3, 4, 5}, default 4
        ``L`` = 0.001, 0.0025, 0.005, 0.01, 0.02 (the paper's three levels are strengths 3-5). On
        finely meshed shapes even strength 3 is large against the edges: on TOSCA it doubles the
        surface area (the area-weighted descriptors see that).
    seed : int
    """
    level = at_strength("noise", NOISE_LEVELS, strength) if level is None else level
    if not level >= 0:
        raise SpecdescError(f"noise level must be non-negative, got {level}")
    rng = np.random.default_rng(seed)
    d = rng.uniform(-level, level, mesh.n_verts) * mesh.bbox_diagonal
    out = mesh.with_verts(mesh.verts + d[:, None] * vertex_normals(mesh))
    return out.renamed(mesh.name)


@register_perturbation("shotnoise", label="shot noise", strengths="0.2%, 0.5%, 1%, 2%, 5% of the vertices moved 5% of the diagonal")
def shotnoise(mesh: Mesh, *, strength: Strength = 3, fraction: float | None = None, distance: float = 0.05,
              seed: int = 0) -> Mesh:
    """Move a random ``fraction`` of the vertices along their normals by ``+-distance * diag``
    (the sign random per vertex); the others stay where they are. Connectivity is unchanged.

    Parameters
    ----------
    mesh : Mesh
    strength : {1, 2, 3, 4, 5}, default 3
        ``fraction`` = 0.2%, 0.5%, 1%, 2%, 5% of the vertices.
    fraction : float, optional
        Replaces ``strength``'s, in (0, 1].
    distance : float, default 0.05
        How far, as a fraction of the bounding-box diagonal.
    seed : int
    """
    fraction = at_strength("shotnoise", SHOT_FRACTIONS, strength) if fraction is None else fraction
    if not 0 < fraction <= 1:
        raise SpecdescError(f"shotnoise fraction must be in (0, 1], got {fraction}")
    if not distance > 0:
        raise SpecdescError(f"shotnoise distance must be positive, got {distance}")
    rng = np.random.default_rng(seed)
    n = max(1, int(round(fraction * mesh.n_verts)))
    hit = rng.choice(mesh.n_verts, size=n, replace=False)
    sign = rng.choice(np.array([-1.0, 1.0]), size=n)
    v = mesh.verts.copy()
    v[hit] += (sign * distance * mesh.bbox_diagonal)[:, None] * vertex_normals(mesh)[hit]
    return mesh.with_verts(v)
