"""The perturbation registry, what a transformation's strengths are, and how one is applied.

Perturbations are pure functions ``Mesh -> Mesh`` (or ``-> PointCloud``) with an explicit seed (the
paper's robustness tests, and the change of representation).

``noise`` moves vertices along their normals, ``scale`` multiplies a shape by a factor drawn from a
set, ``downsample`` collapses edges to a fraction of the vertices (pymeshlab), ``sample_points``
turns a mesh into a point cloud. Each is registered by
name; :func:`perturb` applies one by name; :func:`shape_seed` derives a per-shape seed from a run
seed and the shape's name, so that every shape of a dataset gets its own, repeatable draw.
"""

from __future__ import annotations

import hashlib
import inspect
from typing import Any, Literal

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh
from ..registry import Registry

#: the SHREC'10 robustness benchmark's strengths (Bronstein et al. 2010)
STRENGTHS = (1, 2, 3, 4, 5)
#: the declared type of a transformation's ``strength`` (checked by the registry before any work)
Strength = Literal[1, 2, 3, 4, 5]

#: ``func(mesh, *, seed, **params) -> Mesh | PointCloud``; the mesh and the seed are inputs, not parameters
def _takes_a_seed(name: str, func) -> None:
    """A transformation is always called with ``seed=``: one that takes none is refused when it registers,
    not with a bare TypeError when a benchmark first uses it."""
    try:
        params = inspect.signature(func).parameters
    except (TypeError, ValueError):
        return
    if "seed" not in params and not any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        where = f"{getattr(func, '__module__', '?')}.{getattr(func, '__qualname__', func)}"
        raise SpecdescError(f"transformation {name!r} ({where}) takes no seed: every transformation is called as "
                            f"func(mesh, seed=..., **params); add a keyword `seed: int = 0` (unused if it is "
                            f"deterministic)")


PERTURBATIONS = Registry("perturbation", entry_point_group="specdesc.perturbations", inputs=("mesh", "seed"),
                         check=_takes_a_seed)


def register_perturbation(name: str, *, label: str | None = None, strengths: str | None = None, describe=None,
                          tag=None, keep: bool = False, size=None):
    """Decorator: register ``func(mesh, *, seed, **params) -> Mesh`` under ``name``.

    ``label`` is how reports name it; ``strengths`` says what strengths 1..5 mean (for a SHREC'10
    transformation, which takes ``strength``); ``describe(settings) -> str`` says in words what a
    list of settings (parameter dicts) does, for a report's caption; ``tag(params) -> str`` names one
    setting in a table (default: ``"<name> <strength>"``, or the parameters). ``keep`` says that its
    outputs are worth keeping in the mesh cache, because they cost more to redo than to read (remeshing,
    vertex sampling); the others are redone when a shape is read again. ``size(params, n_verts) -> int``
    bounds its output's vertex count for an input of ``n_verts`` (for the cache's disk estimate; default
    ``n_verts``). All are optional.
    """
    meta = {k: v for k, v in (("label", label), ("strengths", strengths), ("describe", describe), ("tag", tag))
            if v is not None}
    meta["keep"] = bool(keep)
    if size is not None:
        meta["size"] = size
    return PERTURBATIONS.register(name, **meta)


def describe_settings(name: str, settings: list[dict]) -> str:
    """A report's words for ``settings`` of transformation ``name``: its own ``describe``, else its
    label and what its strengths mean."""
    meta = PERTURBATIONS.meta(name)
    if "describe" in meta:
        return meta["describe"](settings)
    return meta["label"] + (f" (strengths: {meta['strengths']})" if meta.get("strengths") else "")


def perturbation_defaults(name: str) -> dict[str, Any]:
    """The parameters of perturbation ``name`` with their defaults."""
    return PERTURBATIONS.parameters(name)


def perturb(mesh: Mesh, name: str, *, seed: int = 0, **params) -> Mesh:
    """Apply the perturbation ``name`` to ``mesh`` with ``seed`` and parameters."""
    PERTURBATIONS.resolve(name, params)
    return PERTURBATIONS.get(name)(mesh, seed=seed, **params)


def shape_seed(seed: int, name: str) -> int:
    """A 32-bit seed from a run seed and a shape name (stable across processes and platforms)."""
    h = hashlib.sha256(f"{int(seed)}:{name}".encode()).digest()
    return int.from_bytes(h[:4], "little")


def at_strength(name: str, table, strength) -> float:
    """``table[strength - 1]``: the value a transformation's ``strength`` (1..5) stands for."""
    if isinstance(strength, bool) or not isinstance(strength, (int, np.integer)) or int(strength) not in STRENGTHS:
        raise SpecdescError(f"{name} strength must be one of 1, 2, 3, 4, 5, got {strength!r}")
    return table[int(strength) - 1]


def setting_tag(name: str, params: dict) -> str:
    """A short label for one setting of transformation ``name``: its own ``tag``, else
    ``"<name> <strength>"`` (``holes 3``), else its parameters (``noise level=0.01``)."""
    meta = PERTURBATIONS.meta(name) if name in PERTURBATIONS else {}
    if "tag" in meta:
        return meta["tag"](params)
    if set(params) == {"strength"}:
        return f"{name} {params['strength']}"
    return f"{name} " + " ".join(f"{k}={v}" for k, v in params.items())
