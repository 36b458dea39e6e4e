"""The operator registry and the Operator type: what every operator plugin registers into.

``A`` is symmetric positive semidefinite (stiffness), ``B`` symmetric positive definite (mass).
Registered operators: ``cotangent`` (libigl cotmatrix + mass; meshes only), ``robust`` (Sharp and
Crane's intrinsic-Delaunay Laplacian on meshes, their tufted point-cloud Laplacian on point clouds)
``graph`` (LESI's heat-kernel graph Laplacian, ``B = D``, on the mesh's edges or a point
cloud's k-nearest-neighbour graph) and ``lle`` (locally linear embedding's ``(I - W)^T (I - W)``). One name, one function per kind of shape it accepts: the kind
of the shape picks the function. An operator's parameters and their defaults live in its
functions' signatures and nowhere else; a parameter two kinds share has one default.
"""

from __future__ import annotations

import functools
import inspect
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
import scipy.sparse as sp

from ..errors import SpecdescError
from ..registry import Registry, check_types, parameter_types

#: name -> :class:`Operator`; the shape is the input, the rest of the signature are parameters
OPERATORS = Registry("operator", entry_point_group="specdesc.operators", inputs=("mesh",))

#: the kinds of shape (``Mesh.kind``, ``PointCloud.kind``, ``TetMesh.kind``)
KINDS = ("mesh", "pointcloud", "tetmesh")


@dataclass(frozen=True)
class Operator:
    """A registered operator: one assembling function per kind of shape, plus what it needs and gives.

    Attributes
    ----------
    name : str
    funcs : dict kind -> callable ``(shape, *, **params) -> (A, B)``
        ``"mesh"`` and/or ``"pointcloud"``.
    instead : dict kind -> str
        For a kind the operator refuses, the operator to use instead (named in the refusal).
    drop_zero_area : bool
        Whether zero-area faces must be removed first (cotangent weights are infinite on them).
    area_mass : bool
        Whether ``B`` measures surface area (its entries sum to the area; eigenvalues scale as
        1/length^2 and follow Weyl's law ``lambda_i ~ 4 pi i / area``), as a Laplace-Beltrami
        discretization's does. The graph Laplacian's ``B`` is the degree matrix: its eigenvalues
        are dimensionless, in [0, 2].
    length_params : dict name -> int
        Parameters given in units of a power of length (the graph's absolute ``t``: 2), so that a
        shape solved at another scale (see :mod:`specdesc.spectrum.compute`) gets them rescaled.
    dim : int
        The dimension of the manifold the operator discretizes: 2 for a surface's Laplace-Beltrami
        operator (its mass measures area), 3 for the ``volume`` operator's solid (its mass measures
        volume, and Weyl's law reads ``lambda_i ~ (6 pi^2 i / V)^(2/3)``).

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> op = get_operator("graph")
    >>> op.kinds, op.area_mass, op.length_params
    (('mesh', 'pointcloud'), False, {'t': 2})
    >>> A, B = op(icosphere(1), t_rule="median")  # parameters checked and completed, then assembled
    >>> A.shape, B.shape, type(A).__name__
    ((42, 42), (42, 42), 'csc_matrix')
    """

    name: str
    funcs: dict[str, Callable[..., tuple[sp.spmatrix, sp.spmatrix]]]
    drop_zero_area: bool = False
    area_mass: bool = True
    instead: dict[str, str] = field(default_factory=dict)
    length_params: dict[str, int] = field(default_factory=dict)
    dim: int = 2

    @property
    def func(self) -> Callable:
        """The function of the first kind registered (the mesh's for the built-ins)."""
        return next(iter(self.funcs.values()))

    @property
    def kinds(self) -> tuple[str, ...]:
        """The kinds of shape the operator accepts."""
        return tuple(k for k in KINDS if k in self.funcs)

    @property
    def __signature__(self) -> inspect.Signature:
        """Every kind's parameters in one signature (the registry reads the parameters off it)."""
        params: dict[str, inspect.Parameter] = {}
        for f in self.funcs.values():
            for p in _keywords(f):
                params.setdefault(p.name, p.replace(kind=inspect.Parameter.KEYWORD_ONLY))
        shape = inspect.Parameter("mesh", inspect.Parameter.POSITIONAL_ONLY)
        return inspect.Signature([shape, *params.values()])

    def parameters(self, kind: str | None = None) -> dict[str, Any]:
        """``{parameter: default}``, of one kind of shape or (None) of all.

        :meth:`defaults` is the same method.

        Parameters
        ----------
        kind : {"mesh", "pointcloud"}, optional
            The kind of shape whose function's parameters are wanted; None (default): the union over
            every kind, in the order of the operator's signature.

        Returns
        -------
        dict
            Parameter name -> default.

        Raises
        ------
        KeyError
            The operator has no function for ``kind`` (a ``KeyError``, not a ``SpecdescError``).

        Examples
        --------
        >>> op = get_operator("graph")
        >>> op.parameters("mesh")
        {'t': None, 't_rule': 'dmax', 'alpha': 0.0}
        >>> op.parameters()  # the point cloud's kNN graph adds n_neighbors
        {'t': None, 't_rule': 'dmax', 'alpha': 0.0, 'n_neighbors': 10}
        """
        if kind is None:
            return OPERATORS.parameters(self.name)
        return {p.name: p.default for p in _keywords(self.funcs[kind])}

    defaults = parameters

    def resolve(self, params: dict[str, Any] | None, kind: str | None = None) -> dict[str, Any]:
        """``params`` checked and completed with the defaults (of ``kind``'s function, or of all).

        A parameter given as None takes the operator's default (and is ignored by an operator
        that does not have it), so that one configuration can switch operators. A parameter of
        another kind of shape (``n_neighbors``, the kNN graph's, for a mesh) is checked but not passed: the
        same settings serve meshes and point clouds alike.

        Parameters
        ----------
        params : dict or None
            Parameter name -> value; None or ``{}`` takes every default.
        kind : {"mesh", "pointcloud"}, optional
            Keep only the parameters of that kind's function. None (default): every parameter of every kind.

        Returns
        -------
        dict
            Parameter name -> value, every parameter present.

        Raises
        ------
        SpecdescError
            An unknown parameter (the message lists the known ones), a value of the wrong type or out of
            its range, or a ``kind`` the operator does not take.

        Examples
        --------
        >>> op = get_operator("graph")
        >>> op.resolve({"t_rule": "median", "n_neighbors": None})
        {'t': None, 't_rule': 'median', 'alpha': 0.0, 'n_neighbors': 10}
        >>> op.resolve({"n_neighbors": 6}, "mesh")  # checked, but not a mesh's parameter
        {'t': None, 't_rule': 'dmax', 'alpha': 0.0}
        >>> try:
        ...     op.resolve({"alpha": 2.0})
        ... except SpecdescError as e:
        ...     print(e)
        operator 'graph': alpha must be a number in [0, 1], got 2.0
        """
        given = {k: v for k, v in (params or {}).items() if v is not None}
        full = OPERATORS.resolve(self.name, given)
        if kind is None:
            return full
        self.check_kind(kind)
        own = self.parameters(kind)
        return {k: full[k] for k in own}

    def accepts(self, shape) -> bool:
        """Whether the operator has a function for ``shape``'s kind.

        Parameters
        ----------
        shape : Mesh or PointCloud
            The shape; one without a ``kind`` attribute counts as a mesh.

        Returns
        -------
        bool
            True when ``shape.kind`` is among :attr:`kinds`.

        Examples
        --------
        >>> import specdesc
        >>> from specdesc.mesh.shapes import icosphere
        >>> cloud = specdesc.sample_points(icosphere(1), 50, seed=0)
        >>> get_operator("cotangent").accepts(icosphere(1)), get_operator("cotangent").accepts(cloud)
        (True, False)
        >>> get_operator("robust").accepts(cloud)
        True
        """
        return getattr(shape, "kind", "mesh") in self.funcs

    def check_kind(self, kind: str, source: str | None = None) -> None:
        """Refuse a kind of shape the operator has no function for, naming what to use instead.

        Parameters
        ----------
        kind : str
            The kind of shape, ``"mesh"`` or ``"pointcloud"``.
        source : str, optional
            The shape's name, for the message.

        Raises
        ------
        SpecdescError
            The operator has no function for ``kind``; the message names the operator given in
            :attr:`instead`, or else the registered operators that accept that kind.

        Examples
        --------
        >>> get_operator("robust").check_kind("pointcloud")  # accepted: nothing happens
        >>> try:
        ...     get_operator("cotangent").check_kind("pointcloud", "scan.xyz")
        ... except SpecdescError as e:
        ...     print(e)
        scan.xyz: the cotangent operator needs a mesh, not a point cloud: use operator 'robust'
        """
        if kind in self.funcs:
            return
        alt = self.instead.get(kind)
        takers = [n for n in OPERATORS.names() if kind in get_operator(n).funcs]
        hint = f"use operator {alt!r}" if alt else f"operators that accept one: {', '.join(takers) or 'none'}"
        raise SpecdescError(f"the {self.name} operator needs {' or '.join(map(_a, self.kinds)) or 'nothing'}, "
                            f"not {_a(kind)}: {hint}", source)

    def __call__(self, shape, **params) -> tuple[sp.csc_matrix, sp.csc_matrix]:
        """``(A, B)`` of ``shape`` with ``params`` checked and completed first."""
        kind = getattr(shape, "kind", "mesh")
        self.check_kind(kind, getattr(shape, "name", None))
        return self.assemble(shape, self.resolve(params, kind))

    def assemble(self, shape, params: dict[str, Any]) -> tuple[sp.csc_matrix, sp.csc_matrix]:
        """``(A, B)`` of ``shape`` with ``params`` resolved already (an :meth:`OperatorSpec.for_kind`).

        ``params`` are passed to the kind's function as they are, unchecked: calling the operator
        (``op(shape, **params)``) checks and completes them first.

        Parameters
        ----------
        shape : Mesh or PointCloud
            The (cleaned) shape; its ``kind`` picks the function.
        params : dict
            Every parameter of that kind's function, resolved.

        Returns
        -------
        A : (n, n) scipy.sparse.csc_matrix of float64
            The stiffness matrix (symmetric positive semidefinite).
        B : (n, n) scipy.sparse.csc_matrix of float64
            The mass matrix (symmetric positive definite); ``n`` is the shape's number of vertices or points.

        Raises
        ------
        SpecdescError
            A matrix has non-finite entries (degenerate faces or coincident vertices).

        Examples
        --------
        >>> from specdesc.mesh.shapes import icosphere
        >>> op = get_operator("cotangent")
        >>> A, B = op.assemble(icosphere(1), op.resolve({}, "mesh"))
        >>> A.shape, A.dtype, round(float(B.sum()), 4)  # a Voronoi mass sums to the area
        ((42, 42), dtype('float64'), 11.6659)
        """
        kind = getattr(shape, "kind", "mesh")
        A, B = self.funcs[kind](shape, **params)
        A, B = sp.csc_matrix(A, dtype=np.float64), sp.csc_matrix(B, dtype=np.float64)
        for nm, M in (("stiffness", A), ("mass", B)):
            if not np.isfinite(M.data).all():
                raise SpecdescError(
                    f"the {self.name} operator's {nm} matrix has non-finite entries "
                    f"(degenerate faces or coincident vertices)",
                    shape.name,
                )
        return A, B


def _freeze(v: Any) -> Any:
    """A hashable copy of a parameter value (lists and dicts become tuples)."""
    if isinstance(v, dict):
        return tuple(sorted((k, _freeze(x)) for k, x in v.items()))
    if isinstance(v, (list, tuple)):
        return tuple(_freeze(x) for x in v)
    return v


@dataclass(frozen=True)
class OperatorSpec:
    """An operator and its fully resolved parameters: made once (:meth:`make`), frozen and hashable; what a
    spectrum request holds, the cache key hashes and a Spectrum records.

    The constructor takes the parameters as they are; :meth:`make` checks and completes them.

    Parameters
    ----------
    name : str
        The registered operator's name.
    params : tuple of (name, value)
        Every parameter of every kind of shape the operator takes, defaults filled in, sorted by name
        (list and dict values made hashable tuples).
    area_mass : bool, default True
        Whether the operator's mass measures area (see :class:`Operator`).

    Examples
    --------
    >>> spec = OperatorSpec.make("graph", {"t_rule": "median"})
    >>> print(spec)
    graph(alpha=0.0, n_neighbors=10, t=None, t_rule='median')
    >>> spec.area_mass, spec == OperatorSpec.make("graph", {"t_rule": "median", "alpha": None})
    (False, True)
    """

    name: str
    params: tuple[tuple[str, Any], ...]
    area_mass: bool = True

    @classmethod
    def make(cls, name: "str | OperatorSpec", params: dict[str, Any] | None = None) -> "OperatorSpec":
        """The spec of registered operator ``name`` with ``params`` checked by its signature (None takes
        the operator's default); an OperatorSpec is returned as it is.

        Parameters
        ----------
        name : str or OperatorSpec
            A registered operator's name, or a spec (returned unchanged).
        params : dict, optional
            The operator's parameters (of any kind of shape it takes); a value None takes the default.
            Must be empty or None when ``name`` is a spec.

        Returns
        -------
        OperatorSpec
            With every parameter of the operator, sorted by name.

        Raises
        ------
        SpecdescError
            An unknown operator or parameter, a value of the wrong type or range, or a spec given with
            parameters.

        Examples
        --------
        >>> spec = OperatorSpec.make("cotangent", {"mass": "barycentric"})
        >>> spec
        OperatorSpec(name='cotangent', params=(('mass', 'barycentric'),), area_mass=True)
        >>> OperatorSpec.make(spec) is spec
        True
        >>> try:
        ...     OperatorSpec.make("cotangent", {"mass": "lumped"})
        ... except SpecdescError as e:
        ...     print(e)
        operator 'cotangent': mass must be one of 'voronoi', 'barycentric', 'full', got 'lumped'
        """
        if isinstance(name, OperatorSpec):
            if params:
                raise SpecdescError("give an OperatorSpec or an operator name with parameters, not both")
            return name
        op = get_operator(name)
        resolved = op.resolve(params)
        return cls(op.name, tuple(sorted((k, _freeze(v)) for k, v in resolved.items())), op.area_mass)

    @property
    def parameters(self) -> dict[str, Any]:
        """The resolved parameters as a dict (a new one at each access)."""
        return dict(self.params)

    def for_kind(self, kind: str) -> dict[str, Any]:
        """The parameters the operator's function for ``kind`` of shape takes (a mesh's graph has no
        ``n_neighbors``); refuses a kind the operator does not take.

        Parameters
        ----------
        kind : str
            ``"mesh"`` or ``"pointcloud"``.

        Returns
        -------
        dict
            Parameter name -> value, ready for :meth:`Operator.assemble`.

        Raises
        ------
        SpecdescError
            The operator has no function for ``kind``.

        Examples
        --------
        >>> spec = OperatorSpec.make("graph", {"n_neighbors": 6})
        >>> spec.for_kind("mesh")
        {'alpha': 0.0, 't': None, 't_rule': 'dmax'}
        >>> spec.for_kind("pointcloud")
        {'alpha': 0.0, 'n_neighbors': 6, 't': None, 't_rule': 'dmax'}
        """
        op = get_operator(self.name)
        op.check_kind(kind)
        own = op.parameters(kind)
        return {k: v for k, v in self.params if k in own}

    def __str__(self) -> str:
        return f"{self.name}(" + ", ".join(f"{k}={v!r}" for k, v in self.params) + ")"


def register_operator(name: str, *, kind: str = "mesh", drop_zero_area: bool = False, area_mass: bool = True,
                      instead: dict[str, str] | None = None, length_params: dict[str, int] | None = None,
                      dim: int = 2):
    """Decorator registering ``func(shape, *, **params) -> (A, B)`` as operator ``name`` for ``kind``.

    Registering a second kind under a registered name adds its function to that operator; the two
    must agree on ``area_mass``, and a parameter both have must have one default. The second
    registration's ``instead`` and ``length_params`` are merged into the operator's;
    its ``drop_zero_area`` is not read (the first registration's stays).

    Parameters
    ----------
    name : str
        The operator's registry name (lowercase).
    kind : {"mesh", "pointcloud"}, default "mesh"
        The kind of shape ``func`` takes.
    drop_zero_area : bool, default False
        Whether zero-area faces must be removed before ``func`` sees a mesh.
    area_mass : bool, default True
        Whether ``B`` measures surface area (see :class:`Operator`).
    instead : dict kind -> str, optional
        For a kind the operator refuses, the operator to name instead in the refusal.
    length_params : dict name -> int, optional
        Parameters in units of a power of length, rescaled with the shape (see :class:`Operator`).
    dim : int, default 2
        The manifold's dimension: 2 for a surface operator, 3 for a solid's (see :class:`Operator`).

    Returns
    -------
    callable
        The decorator. It registers ``func`` and returns a wrapper of it that, called directly, holds
        the parameters to their annotated types first; the registry keeps ``func`` itself.

    Raises
    ------
    SpecdescError
        An unknown ``kind`` (when called). When decorating: a name that is not lowercase, a kind already
        registered under ``name``, or a second kind that disagrees on ``area_mass`` or on a shared
        parameter's default.

    Examples
    --------
    >>> import specdesc
    >>> from specdesc.mesh.shapes import icosphere
    >>> @register_operator("umbrella_demo", area_mass=False)
    ... def umbrella_demo(mesh, *, weight: float = 1.0):
    ...     W = weight * mesh.adjacency().astype(float)
    ...     D = sp.diags(np.asarray(W.sum(axis=1)).ravel())
    ...     return D - W, D
    >>> try:
    ...     print(get_operator("umbrella_demo").kinds, OPERATORS.parameters("umbrella_demo"))
    ...     s = specdesc.compute_spectrum(icosphere(1), "umbrella_demo", k=3, cache=False)
    ...     print([round(float(x), 4) for x in s.evals])
    ...     umbrella_demo(icosphere(1), weight="heavy")  # a direct call checks the types too
    ... except SpecdescError as e:
    ...     print(e)
    ... finally:
    ...     _ = OPERATORS._items.pop("umbrella_demo")  # unregistered: the example leaves no trace
    ('mesh',) {'weight': 1.0}
    [0.0, 0.17, 0.17]
    operator 'umbrella_demo': weight must be a number, got 'heavy'
    """
    if kind not in KINDS:
        raise SpecdescError(f"unknown kind of shape {kind!r}; kinds: {', '.join(KINDS)}")

    def deco(func):
        if name not in OPERATORS:
            OPERATORS.add(name, Operator(name, {kind: func}, drop_zero_area, area_mass, dict(instead or {}),
                                         dict(length_params or {}), int(dim)))
            return _checked(name, func)
        op = get_operator(name)
        if kind in op.funcs:
            raise SpecdescError(f"operator {name!r} already has a function for {kind}")
        if op.area_mass != area_mass:
            raise SpecdescError(f"operator {name!r}: area_mass={area_mass} for {kind}, {op.area_mass} before")
        if op.dim != dim:
            raise SpecdescError(f"operator {name!r}: dim={dim} for {kind}, {op.dim} before")
        shared = OPERATORS.parameters(name)
        for p in _keywords(func):
            if p.name in shared and shared[p.name] != p.default:
                raise SpecdescError(f"operator {name!r}: parameter {p.name} defaults to {p.default!r} for {kind}, "
                                    f"{shared[p.name]!r} for the other kind")
        op.funcs[kind] = func
        op.instead.update(instead or {})
        op.length_params.update(length_params or {})
        return _checked(name, func)

    return deco


def _checked(name: str, func):
    """``func`` called directly (``specdesc.operators.graph(mesh, alpha=2)``) with its parameters held to
    their declared types first, as :meth:`Operator.resolve` holds them on the registry's path; the
    registry keeps ``func`` itself, so that a spec's parameters, checked once when it is made, are not
    checked again for every shape."""
    types_ = parameter_types(func)

    @functools.wraps(func)
    def checked(shape, **params):
        check_types(f"operator {name!r}", types_, params)
        return func(shape, **params)

    return checked


def _a(kind: str) -> str:
    return {"mesh": "a mesh", "pointcloud": "a point cloud"}.get(kind, repr(kind))


def _keywords(func) -> list[inspect.Parameter]:
    """The parameters of an operator function: every keyword parameter after the shape."""
    ps = list(inspect.signature(func).parameters.values())[1:]
    return [p for p in ps if p.kind in (inspect.Parameter.KEYWORD_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)]


def get_operator(name: str) -> Operator:
    """The registered operator ``name`` (plugins loaded on the first look-up).

    Parameters
    ----------
    name : str
        A registered operator's name.

    Returns
    -------
    Operator
        Its :class:`Operator`.

    Raises
    ------
    SpecdescError
        An unknown name; the message lists the known ones and suggests a close one.

    Examples
    --------
    >>> get_operator("cotangent").kinds
    ('mesh',)
    >>> try:
    ...     get_operator("grph")
    ... except SpecdescError as e:
    ...     print(e)
    unknown operator 'grph'; known: cotangent, graph, ... Did you mean 'graph'?...
    """
    return OPERATORS.get(name)
