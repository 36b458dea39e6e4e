"""Perturbations: pure functions ``Mesh -> Mesh`` with an explicit seed (the paper's robustness tests).

``noise`` moves vertices along their normals, ``scale`` multiplies a shape by a factor drawn from a
set, ``downsample`` collapses edges to a fraction of the vertices (pymeshlab). Each is registered by
name; :func:`perturb` applies one by name; :func:`shape_seed` derives a per-shape seed from a run
seed and the shape's name, so that every shape of a dataset gets its own, repeatable draw.
"""

from __future__ import annotations

import hashlib
import inspect
from typing import Any

from ..errors import SpecdescError
from ..mesh.core import Mesh
from ..registry import Registry

PERTURBATIONS = Registry("perturbation", entry_point_group="specdesc.perturbations")


def register_perturbation(name: str):
    """Decorator: register ``func(mesh, *, seed, **params) -> Mesh`` under ``name``."""
    return PERTURBATIONS.register(name)


def perturbation_defaults(name: str) -> dict[str, Any]:
    sig = inspect.signature(PERTURBATIONS.get(name))
    return {k: p.default for k, p in sig.parameters.items() if p.kind is p.KEYWORD_ONLY and k != "seed"}


def perturb(mesh: Mesh, name: str, *, seed: int = 0, **params) -> Mesh:
    """Apply the perturbation ``name`` to ``mesh`` with ``seed`` and parameters."""
    func = PERTURBATIONS.get(name)
    bad = set(params) - set(perturbation_defaults(name))
    if bad:
        raise SpecdescError(f"perturbation {name!r} has no parameter {', '.join(sorted(bad))}; "
                            f"its parameters: {', '.join(perturbation_defaults(name))}")
    return func(mesh, seed=seed, **params)


def shape_seed(seed: int, name: str) -> int:
    """A 32-bit seed from a run seed and a shape name (stable across processes and platforms)."""
    h = hashlib.sha256(f"{int(seed)}:{name}".encode()).digest()
    return int.from_bytes(h[:4], "little")


from . import downsample, noise, scale  # noqa: E402,F401  (registration)
from .dataset import PerturbedDataset  # noqa: E402

__all__ = ["PERTURBATIONS", "PerturbedDataset", "perturb", "perturbation_defaults", "register_perturbation",
           "shape_seed"]
