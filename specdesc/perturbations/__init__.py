"""Perturbations: pure functions ``Mesh -> Mesh`` (or ``-> PointCloud``) with an explicit seed (the
paper's robustness tests, and the change of representation).

``noise`` moves vertices along their normals, ``scale`` multiplies a shape by a factor drawn from a
set, ``downsample`` collapses edges to a fraction of the vertices (pymeshlab), ``sample_points``
turns a mesh into a point cloud, and SHREC'10's transformations take a strength 1..5. Each is a
module of this package that registers itself with :func:`register_perturbation` from
:mod:`specdesc.perturbations.base`, as a plugin of another package does; every module here is imported.
"""

from .._plugins import import_submodules
from .base import (PERTURBATIONS, STRENGTHS, Strength, at_strength, describe_settings, perturb,
                   perturbation_defaults, register_perturbation, setting_tag, shape_seed)

import_submodules(__name__, __path__)

__all__ = ["PERTURBATIONS", "STRENGTHS", "Strength", "at_strength", "describe_settings", "perturb",
           "perturbation_defaults", "register_perturbation", "setting_tag", "shape_seed"]
