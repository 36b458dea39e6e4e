"""Downsampling by quadric edge collapse (pymeshlab), topology preserved and checked."""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh
from .base import Strength, at_strength, register_perturbation


def describe_downsample(settings: list[dict]) -> str:
    """The paper's downsampling in words (a report caption)."""
    return f"downsampling to {100 * settings[0]['fraction']:g}% of the vertices"


@register_perturbation("downsample", label="downsampling", describe=describe_downsample,
                       tag=lambda params: f"downsample {100 * params.get('fraction', 0.2):g}%")
def downsample(mesh: Mesh, *, fraction: float = 0.2, tolerance: float = 0.05, seed: int = 0) -> Mesh:
    """Quadric edge collapse to ``fraction`` of the vertices (Bronstein et al. 2011: 20%).

    The face target is ``fraction`` of the faces, which on a closed triangle mesh is the same
    fraction of vertices (``F = 2V - 4 + 4g``); topology is preserved. The result is checked: the
    vertex count within ``tolerance`` (relative) of ``fraction * n_verts``, and as many connected
    components as the input.

    Parameters
    ----------
    mesh : Mesh
    fraction : float, default 0.2
    tolerance : float, default 0.05
    seed : int
        Unused (the collapse is deterministic); accepted like every perturbation's.

    Raises
    ------
    SpecdescError
        When the check fails (the message says by how much).
    """
    if not 0 < fraction <= 1:
        raise SpecdescError(f"downsample fraction must be in (0, 1], got {fraction}")
    if fraction == 1:
        return mesh
    target_v = fraction * mesh.n_verts
    f_target = max(4, int(round(fraction * len(mesh.triangles))))
    out = _collapse(mesh, f_target)
    err = out.n_verts / target_v - 1
    if abs(err) > tolerance:  # boundaries and genus shift F/V: correct the face target once
        out = _collapse(mesh, max(4, int(round(f_target / (1 + err)))))
        err = out.n_verts / target_v - 1
    if abs(err) > tolerance:
        raise SpecdescError(f"downsampling reached {out.n_verts} vertices, {100 * err:+.1f}% off the target "
                            f"{target_v:.0f}", mesh.name)
    c_in, c_out = mesh.components()[0], out.components()[0]
    if c_in != c_out:
        raise SpecdescError(f"downsampling changed the number of components from {c_in} to {c_out}", mesh.name)
    return out


def _collapse(mesh: Mesh, n_faces: int, *, quality: float = 0.3, keep_normals: bool = False) -> Mesh:
    """Garland and Heckbert's quadric edge collapse (pymeshlab) to ``n_faces`` faces, topology kept;
    ``quality`` penalizes thin triangles (pymeshlab's ``qualitythr``), ``keep_normals`` refuses a
    collapse that flips a face."""
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=np.asarray(mesh.verts, dtype=np.float64),
                               face_matrix=np.asarray(mesh.triangles, dtype=np.int32)))
    # every parameter explicit: pymeshlab remembers a filter's last values within a process
    ms.meshing_decimation_quadric_edge_collapse(targetfacenum=int(n_faces), targetperc=0.0, qualitythr=float(quality),
                                                preserveboundary=True, boundaryweight=1.0,
                                                preservenormal=bool(keep_normals),
                                                preservetopology=True, optimalplacement=True, planarquadric=False,
                                                planarweight=0.001, qualityweight=False, autoclean=True,
                                                selected=False)
    m = ms.current_mesh()
    return Mesh(m.vertex_matrix(), m.face_matrix(), name=mesh.name)


#: strength 1..5 -> the fraction of the vertices kept (SHREC'10's "sampling")
SAMPLING_FRACTIONS = (0.5, 0.2, 0.1, 0.05, 0.025)


@register_perturbation("sampling", keep=True, size=lambda p, n: int(1.05 * n * (p.get("fraction") or at_strength("sampling", SAMPLING_FRACTIONS, p.get("strength", 3)))) + 1,
                       label="sampling", strengths="50%, 20%, 10%, 5%, 2.5% of the vertices kept")
def sampling(mesh: Mesh, *, strength: Strength = 3, fraction: float | None = None, seed: int = 0) -> Mesh:
    """:func:`downsample` at five strengths: quadric edge collapse to 50%, 20%, 10%, 5%, 2.5% of the
    vertices (topology kept; the vertex count within 5% of the target, checked).

    Parameters
    ----------
    mesh : Mesh
    strength : {1, 2, 3, 4, 5}, default 3
    fraction : float, optional
        Replaces ``strength``'s, in (0, 1].
    seed : int
        Unused (the collapse is deterministic).
    """
    fraction = at_strength("sampling", SAMPLING_FRACTIONS, strength) if fraction is None else fraction
    return downsample(mesh, fraction=fraction, seed=seed)
