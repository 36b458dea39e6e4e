"""Discrete Laplace operators, each returning ``(A, B)`` for the problem ``A x = lambda B x``.

``A`` is symmetric positive semidefinite (stiffness), ``B`` symmetric positive definite (mass).
Registered operators: ``cotangent`` (libigl cotmatrix + mass), ``robust`` (Sharp and Crane's
intrinsic-Delaunay Laplacian) and ``graph`` (LESI's heat-kernel graph Laplacian, ``B = D``). An
operator's parameters and their defaults live in its function's signature and nowhere else.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError
from ..registry import Registry

#: name -> :class:`Operator`; the mesh is the input, the rest of the signature are parameters
OPERATORS = Registry("operator", inputs=("mesh",))


@dataclass(frozen=True)
class Operator:
    """A registered operator: the assembling function plus what it needs and gives.

    Attributes
    ----------
    name : str
    func : callable ``(mesh, *, **params) -> (A, B)``
    drop_zero_area : bool
        Whether zero-area faces must be removed first (cotangent weights are infinite on them).
    area_mass : bool
        Whether ``B`` measures surface area (its entries sum to the area; eigenvalues scale as
        1/length^2 and follow Weyl's law ``lambda_i ~ 4 pi i / area``), as a Laplace-Beltrami
        discretization's does. The graph Laplacian's ``B`` is the degree matrix: its eigenvalues
        are dimensionless, in [0, 2].
    """

    name: str
    func: Callable[..., tuple[sp.spmatrix, sp.spmatrix]]
    drop_zero_area: bool = False
    area_mass: bool = True

    @property
    def __wrapped__(self):  # the registry reads the parameters off the function's signature
        return self.func

    def defaults(self) -> dict[str, Any]:
        return OPERATORS.parameters(self.name)

    def resolve(self, params: dict[str, Any] | None) -> dict[str, Any]:
        """``params`` checked and completed with the defaults.

        A parameter given as None takes the operator's default (and is ignored by an operator
        that does not have it), so that one configuration can switch operators.
        """
        given = {k: v for k, v in (params or {}).items() if v is not None}
        return OPERATORS.resolve(self.name, given)

    def __call__(self, mesh, **params) -> tuple[sp.csc_matrix, sp.csc_matrix]:
        A, B = self.func(mesh, **self.resolve(params))
        A, B = sp.csc_matrix(A, dtype=np.float64), sp.csc_matrix(B, dtype=np.float64)
        for nm, M in (("stiffness", A), ("mass", B)):
            if not np.isfinite(M.data).all():
                raise SpecdescError(
                    f"the {self.name} operator's {nm} matrix has non-finite entries "
                    f"(degenerate faces or coincident vertices)",
                    mesh.name,
                )
        return A, B


def register_operator(name: str, *, drop_zero_area: bool = False, area_mass: bool = True):
    """Decorator registering ``func(mesh, *, **params) -> (A, B)`` as operator ``name``."""

    def deco(func):
        OPERATORS.add(name, Operator(name, func, drop_zero_area, area_mass))
        return func

    return deco


def get_operator(name: str) -> Operator:
    return OPERATORS.get(name)


from . import cotangent, graph, robust  # noqa: E402,F401  (registration)

__all__ = ["OPERATORS", "Operator", "register_operator", "get_operator"]
