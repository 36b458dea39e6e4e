"""Perturbations: pure functions ``Mesh -> Mesh`` (or ``-> PointCloud``) with an explicit seed (the
paper's robustness tests, and the change of representation).

``noise`` moves vertices along their normals, ``scale`` multiplies a shape by a factor drawn from a
set, ``downsample`` collapses edges to a fraction of the vertices (pymeshlab), ``sample_points``
turns a mesh into a point cloud. Each is registered by
name; :func:`perturb` applies one by name; :func:`shape_seed` derives a per-shape seed from a run
seed and the shape's name, so that every shape of a dataset gets its own, repeatable draw.
"""

from __future__ import annotations

import hashlib
from typing import Any

from ..mesh.core import Mesh
from ..registry import Registry

#: ``func(mesh, *, seed, **params) -> Mesh | PointCloud``; the mesh and the seed are inputs, not parameters
PERTURBATIONS = Registry("perturbation", entry_point_group="specdesc.perturbations", inputs=("mesh", "seed"))


def register_perturbation(name: str):
    """Decorator: register ``func(mesh, *, seed, **params) -> Mesh`` under ``name``."""
    return PERTURBATIONS.register(name)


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


from . import cuts, downsample, flips, local_scale, noise, remesh, sampling, scale, topology  # noqa: E402,F401  (registration)
from .dataset import PerturbedDataset  # noqa: E402

__all__ = ["PERTURBATIONS", "PerturbedDataset", "perturb", "perturbation_defaults", "register_perturbation",
           "shape_seed"]
