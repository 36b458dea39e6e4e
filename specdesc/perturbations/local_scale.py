"""Local scaling (SHREC'10): one geodesic neighbourhood grown with a smooth falloff."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh
from ..mesh.geodesic import edge_length_graph, geodesic_distances
from .base import Strength, at_strength, register_perturbation
from .edit import triangle_mesh, vertex_areas

#: strength 1..5 -> the scale factor at the centre of the neighbourhood
LOCAL_FACTORS = (1.2, 1.4, 1.6, 1.8, 2.0)


@register_perturbation("local_scale", label="local scale", strengths="factor 1.2, 1.4, 1.6, 1.8, 2.0 at the core of one geodesic neighbourhood")
def local_scale(mesh: Mesh, *, strength: Strength = 3, factor: float | None = None, radius: float = 0.2,
                seed: int = 0) -> Mesh:
    """Grow the geodesic neighbourhood of a random vertex by up to ``factor``, with a smooth falloff:
    ``x' = c + (x - c) * (1 + (factor - 1) * w(d(x) / R))``, ``d`` the distance from the vertex along
    the edges, ``R = radius * sqrt(area)``, ``c`` the area-weighted centroid of the neighbourhood
    (inside a limb, below a flat patch: the part grows in every direction, it does not slide along
    the surface), and ``w`` 1 up to ``u = 1/4``, a smoothstep down to 0 at ``u = 1``.

    What it promises, checked: vertices at ``d >= R`` do not move; the core (``u <= 1/4``) is
    scaled exactly by ``factor`` about ``c`` (its area by ``factor^2``); no triangle turns over (its
    normal against the original's). On a flat patch the radial map ``r (1 + (factor - 1) w(r / R))``
    is one-to-one for ``factor`` up to 2.33 (its derivative stays positive); curved patches fold
    sooner or later than that, hence the check. Connectivity is unchanged. Centres are drawn in proportion to
    area; a centre whose neighbourhood would fold is replaced by another (up to 10).

    Parameters
    ----------
    mesh : Mesh
    strength : {1, 2, 3, 4, 5}, default 3
        ``factor`` = 1.2, 1.4, 1.6, 1.8, 2.0.
    factor : float, optional
        Replaces ``strength``'s; positive (below 1 it shrinks the part).
    radius : float, default 0.2
        ``R`` relative to the square root of the surface area.
    seed : int

    Raises
    ------
    SpecdescError
        When triangles turn over for every centre tried (the message says how many at the last).
    """
    factor = at_strength("local_scale", LOCAL_FACTORS, strength) if factor is None else factor
    if not factor > 0:
        raise SpecdescError(f"local_scale factor must be positive, got {factor}")
    if not radius > 0:
        raise SpecdescError(f"local_scale radius must be positive, got {radius}")
    m = triangle_mesh(mesh)
    t, areas = m.triangles, m.triangle_areas()
    R = radius * np.sqrt(float(areas.sum()))
    G = edge_length_graph(m.verts, m.edges)
    vmass = vertex_areas(t, areas, m.n_verts)
    rng = np.random.default_rng(seed)
    n0 = _normals(m.verts, t)
    flipped = 0
    for c in rng.choice(m.n_verts, size=min(10, m.n_verts), replace=False, p=vmass / vmass.sum()):
        u = geodesic_distances(G, c, limit=R) / R
        w = falloff(u)
        x = m.verts
        inside = u < 1
        centre = (vmass[inside, None] * x[inside]).sum(axis=0) / vmass[inside].sum()
        out = centre + (x - centre) * (1 + (factor - 1) * w)[:, None]
        out[~inside] = x[~inside]  # exactly
        flipped = int((np.einsum("ij,ij->i", _normals(out, t), n0) <= 0).sum())
        if flipped == 0:
            return m.with_verts(out) if m is mesh else Mesh._from_csr(out, mesh.face_data, mesh.face_offsets,
                                                                       mesh.name)
    raise SpecdescError(f"local_scale: {flipped} triangles turn over at factor {factor} (10 centres tried)",
                        mesh.name)


def falloff(u: np.ndarray) -> np.ndarray:
    """1 for ``u <= 1/4``, ``1 - smoothstep((u - 1/4) / (3/4))`` between, 0 from ``u = 1`` (inf included)."""
    s = np.clip((np.asarray(u, dtype=np.float64) - 0.25) / 0.75, 0.0, 1.0)
    return 1 - s * s * (3 - 2 * s)


def _normals(x: np.ndarray, t: np.ndarray) -> np.ndarray:
    return np.cross(x[t[:, 1]] - x[t[:, 0]], x[t[:, 2]] - x[t[:, 0]])
