"""The Laplacian of the solid: linear tetrahedral finite elements (libigl), Neumann or Dirichlet.

Shape-DNA was defined for surfaces and for bodies (Reuter, Wolter and Peinecke 2006): the spectrum of the
Laplacian on the solid a closed surface bounds is a second fingerprint, which reads thickness, and is
invariant only to the bendings that keep the volume's metric. On a :class:`~specdesc.mesh.tetmesh.TetMesh`
the operator assembles it directly; on a closed :class:`~specdesc.mesh.Mesh` it first tetrahedralizes the
enclosed solid (:func:`~specdesc.mesh.tetrahedralize.tetrahedralize`, cached like a kept mesh).

The stiffness is libigl's ``cotmatrix`` on tetrahedra, the linear FEM stiffness ``int grad phi_i . grad
phi_j`` written with the cotangents of the dihedral angles; the mass is libigl's ``massmatrix``: lumped
(``barycentric``: a quarter of every incident tetrahedron's volume, LaPy's ``lump=True``) or the full
linear-FEM mass (``full``, LaPy's default). The mass sums to the volume, so the eigenvalues scale as
1/length^2 and follow Weyl's law in 3-D, ``l_i ~ (6 pi^2 i / V)^(2/3)``.
"""

from __future__ import annotations

from typing import Literal

import igl
import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError
from .base import register_operator

MASS_TYPES = {"barycentric": igl.MASSMATRIX_TYPE_BARYCENTRIC, "full": igl.MASSMATRIX_TYPE_FULL}


def fem_matrices(tet, *, mass: str = "barycentric", boundary: str = "neumann"):
    """Stiffness and mass of a tetrahedral mesh, with the boundary condition applied.

    Parameters
    ----------
    tet : TetMesh
    mass : {"barycentric", "full"}, default "barycentric"
    boundary : {"neumann", "dirichlet"}, default "neumann"
        ``dirichlet`` keeps the interior vertices only (the eigenfunctions vanish on the boundary).

    Returns
    -------
    A, B : (n, n) scipy.sparse.csc_matrix
        ``n`` is the number of vertices (Neumann) or of interior vertices (Dirichlet).

    Raises
    ------
    SpecdescError
        An unknown mass or boundary condition, or (Dirichlet) a mesh with no interior vertex.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> from specdesc.mesh.tetrahedralize import tetrahedralize
    >>> ball = tetrahedralize(icosphere(2), cache=False)
    >>> A, B = fem_matrices(ball)
    >>> A.shape == (ball.n_verts, ball.n_verts), round(float(B.sum()), 6) == round(ball.volume, 6)
    (True, True)
    >>> Ad, Bd = fem_matrices(ball, boundary="dirichlet")
    >>> Ad.shape[0] == ball.n_verts - len(ball.boundary_vertices)
    True
    """
    if mass not in MASS_TYPES:
        raise SpecdescError(f"unknown mass {mass!r} for the volume operator; choose {' or '.join(MASS_TYPES)}",
                            tet.name)
    if boundary not in ("neumann", "dirichlet"):
        raise SpecdescError(f"unknown boundary condition {boundary!r}; choose neumann or dirichlet", tet.name)
    V = np.ascontiguousarray(tet.verts)
    T = np.ascontiguousarray(tet.tets, dtype=np.int64)
    A = sp.csc_matrix(-igl.cotmatrix(V, T))
    B = sp.csc_matrix(igl.massmatrix(V, T, MASS_TYPES[mass]))
    if boundary == "dirichlet":
        inner = np.setdiff1d(np.arange(tet.n_verts), tet.boundary_vertices)
        if not len(inner):
            raise SpecdescError("the tetrahedral mesh has no interior vertex: no Dirichlet problem to solve "
                                "(refine it, a smaller edge_length)", tet.name)
        A, B = A[inner][:, inner].tocsc(), B[inner][:, inner].tocsc()
    return A, B


@register_operator("volume", kind="tetmesh", dim=3)
def volume_tetmesh(tet, *, mass: Literal["barycentric", "full"] = "barycentric",
                   boundary: Literal["neumann", "dirichlet"] = "neumann"):
    """The solid's Laplacian on a tetrahedral mesh: see :func:`fem_matrices`.

    Parameters
    ----------
    tet : TetMesh
    mass : {"barycentric", "full"}, default "barycentric"
        Lumped (a quarter of each incident tetrahedron's volume) or the full linear-FEM mass.
    boundary : {"neumann", "dirichlet"}, default "neumann"
        Reuter's and LaPy's default is Neumann (zero normal derivative: a free body; one zero eigenvalue).

    Returns
    -------
    A, B : (n, n) scipy.sparse.csc_matrix

    Examples
    --------
    >>> from specdesc.mesh.tetmesh import TetMesh
    >>> tet = TetMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2, 3]])
    >>> A, B = volume_tetmesh(tet)
    >>> A.shape, round(float(B.sum()), 4)
    ((4, 4), 0.1667)
    """
    return fem_matrices(tet, mass=mass, boundary=boundary)


@register_operator("volume", kind="mesh", dim=3, drop_zero_area=True)
def volume(mesh, *, mass: Literal["barycentric", "full"] = "barycentric",
           boundary: Literal["neumann", "dirichlet"] = "neumann", edge_length: float = 2.0,
           mesher: Literal["lattice", "tetgen", "ftetwild"] = "lattice"):
    """The Laplacian of the solid a closed surface bounds, on its tetrahedralization.

    Parameters
    ----------
    mesh : Mesh
        A triangle surface: the lattice mesher (the default) takes one with holes or self-intersections,
        TetGen needs it closed and clean.
    mass : {"barycentric", "full"}, default "barycentric"
    boundary : {"neumann", "dirichlet"}, default "neumann"
    edge_length : float, default 2.0
        The element size over the surface's mean edge length (the lattice's spacing).
    mesher : {"lattice", "tetgen", "ftetwild"}, default "lattice"
        See :func:`~specdesc.mesh.tetrahedralize.tetrahedralize`.

    Returns
    -------
    A, B : (n, n) scipy.sparse.csc_matrix
        On the tetrahedral mesh's vertices (more than the surface's: its interior too).

    Raises
    ------
    SpecdescError
        The surface does not bound a solid, or the mesher fails (:func:`~specdesc.mesh.tetrahedralize.tetrahedralize`).

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> A, B = volume(icosphere(2))
    >>> A.shape == B.shape, A.shape[0] >= 1000  # the solid's vertices: the lattice refines to at least 1,000
    (True, True)
    """
    from ..mesh.tetrahedralize import tetrahedralize

    return fem_matrices(tetrahedralize(mesh, edge_length=edge_length, mesher=mesher), mass=mass, boundary=boundary)
