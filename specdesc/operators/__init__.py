"""Discrete Laplace operators, each returning ``(A, B)`` for the problem ``A x = lambda B x``.

``A`` is symmetric positive semidefinite (stiffness), ``B`` symmetric positive definite (mass).
Registered operators: ``cotangent`` (libigl cotmatrix + mass), ``robust`` (intrinsic-Delaunay
Laplacian, optional package) and ``graph`` (LESI's heat-kernel graph Laplacian, ``B = D``).
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError
from ..registry import Registry

OPERATORS = Registry("operator")


@dataclass(frozen=True)
class Operator:
    """A registered operator: the assembling function plus what cleaning it needs.

    Attributes
    ----------
    name : str
    func : callable ``(mesh, **params) -> (A, B)``
    drop_zero_area : bool
        Whether zero-area faces must be removed first (cotangent weights are infinite on them).
    """

    name: str
    func: Callable[..., tuple[sp.spmatrix, sp.spmatrix]]
    drop_zero_area: bool = False

    def defaults(self) -> dict[str, Any]:
        sig = inspect.signature(self.func)
        return {k: p.default for k, p in sig.parameters.items() if p.kind is p.KEYWORD_ONLY}

    def resolve(self, params: dict[str, Any]) -> dict[str, Any]:
        """``params`` completed with the defaults; an unknown parameter is an error."""
        d = self.defaults()
        unknown = set(params) - set(d)
        if unknown:
            raise SpecdescError(
                f"operator {self.name!r} has no parameter {', '.join(sorted(unknown))}; "
                f"its parameters: {', '.join(d) or 'none'}"
            )
        d.update(params)
        return d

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


def register_operator(name: str, *, drop_zero_area: bool = False):
    """Decorator registering ``func(mesh, *, **params) -> (A, B)`` as operator ``name``."""

    def deco(func):
        OPERATORS.add(name, Operator(name, func, drop_zero_area))
        return func

    return deco


def get_operator(name: str) -> Operator:
    return OPERATORS.get(name)


from . import cotangent, graph, robust  # noqa: E402,F401  (registration)

__all__ = ["OPERATORS", "Operator", "register_operator", "get_operator"]
