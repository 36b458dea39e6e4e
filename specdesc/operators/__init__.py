"""Discrete Laplace operators, each returning ``(A, B)`` for the problem ``A x = lambda B x``.

``A`` is symmetric positive semidefinite (stiffness), ``B`` symmetric positive definite (mass).
Registered operators: ``cotangent`` (libigl cotmatrix + mass; meshes only), ``robust`` (Sharp and
Crane's intrinsic-Delaunay Laplacian on meshes, their tufted point-cloud Laplacian on point clouds),
``graph`` (LESI's heat-kernel graph Laplacian, ``B = D``, on the mesh's edges or a point cloud's
k-nearest-neighbour graph) and ``lle`` (locally linear embedding's ``(I - W)^T (I - W)``). Each is a
module of this package that registers itself with :func:`register_operator` from
:mod:`specdesc.operators.base`, as a plugin of another package does; every module here is imported.
"""

from .._plugins import import_submodules
from .base import KINDS, OPERATORS, Operator, OperatorSpec, get_operator, register_operator

import_submodules(__name__, __path__)

__all__ = ["KINDS", "OPERATORS", "Operator", "OperatorSpec", "register_operator", "get_operator"]
