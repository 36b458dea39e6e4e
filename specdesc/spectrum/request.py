"""Which spectrum to compute: a request, and the grouping of requests into solves.

A :class:`SpectrumRequest` names an operator, its parameters (checked by the operator's own
signature, defaults filled in), how many nonzero eigenvalues and how many of their eigenvectors
are wanted. It is a value: descriptors make them, but nothing here knows about descriptors.
:func:`solve_requests` serves a list of requests on one shape with one eigen-solve per distinct
(operator, parameters), sized for the largest need of the group.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import SpecdescError
from ..operators.base import OperatorSpec, _freeze
from .compute import CacheArg, compute_spectrum
from .record import Spectrum

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SpectrumRequest:
    """What a consumer (a descriptor) needs from the eigen-backend.

    Build one with :meth:`make`, which checks the operator and its parameters once (the constructor
    checks nothing). Frozen and hashable.

    Parameters
    ----------
    spec : OperatorSpec
        The operator and its resolved parameters.
    n_nonzero : int
        Nonzero eigenvalues wanted (after one zero mode per connected component).
    n_vectors : int, default 0
        How many of them need eigenvectors (0: none).

    Examples
    --------
    >>> req = SpectrumRequest.make("graph", {"t_rule": "median"}, n_nonzero=6, n_vectors=2)
    >>> print(req)
    graph(alpha=0.0, n_neighbors=10, t=None, t_rule='median'): 6 eigenvalues, 2 eigenvectors
    >>> req.operator, req.n_nonzero, req.n_vectors
    ('graph', 6, 2)
    """

    spec: OperatorSpec
    n_nonzero: int
    n_vectors: int = 0

    @classmethod
    def make(cls, operator: "str | OperatorSpec", params: dict[str, Any] | None = None, *, n_nonzero: int,
             n_vectors: int = 0) -> "SpectrumRequest":
        """A checked request: the operator must be registered and accept ``params``.

        Parameters
        ----------
        operator : str or OperatorSpec
            A registered operator's name, or a spec (then ``params`` must be empty).
        params : dict, optional
            The operator's parameters; None values take the defaults.
        n_nonzero : int
            Nonzero eigenvalues wanted, at least 1.
        n_vectors : int, default 0
            How many of them need eigenvectors, from 0 to ``n_nonzero``.

        Returns
        -------
        SpectrumRequest
            With the operator spec resolved (every parameter, defaults filled in).

        Raises
        ------
        SpecdescError
            ``n_nonzero`` or ``n_vectors`` not an integer in range (a bool is refused), more vectors
            than eigenvalues, an unknown operator, or parameters it refuses.

        Examples
        --------
        >>> SpectrumRequest.make("cotangent", n_nonzero=10).params
        (('mass', 'voronoi'),)
        >>> try:
        ...     SpectrumRequest.make("cotangent", n_nonzero=3, n_vectors=4)
        ... except SpecdescError as e:
        ...     print(e)
        a spectrum request cannot want 4 eigenvectors of 3 eigenvalues
        """
        for what, n, least in (("n_nonzero", n_nonzero, 1), ("n_vectors", n_vectors, 0)):
            if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < least:
                raise SpecdescError(f"a spectrum request needs an integer {what} >= {least}, got {n!r}")
        if n_vectors > n_nonzero:
            raise SpecdescError(f"a spectrum request cannot want {n_vectors} eigenvectors of {n_nonzero} eigenvalues")
        return cls(OperatorSpec.make(operator, params), int(n_nonzero), int(n_vectors))

    @property
    def operator(self) -> str:
        """The operator's registry name (``spec.name``)."""
        return self.spec.name

    @property
    def params(self) -> tuple[tuple[str, Any], ...]:
        """The resolved parameters as sorted ``(name, value)`` pairs (``spec.params``)."""
        return self.spec.params

    @property
    def operator_params(self) -> dict[str, Any]:
        """The resolved parameters as a new dict (``spec.parameters``)."""
        return self.spec.parameters

    @property
    def group(self) -> OperatorSpec:
        """Requests with the same group (operator spec) are served by one solve."""
        return self.spec

    def matches(self, spectrum) -> bool:
        """Whether ``spectrum`` is of this request's operator and, where it records them, parameters.

        A spectrum records the parameters of its kind of shape only (a mesh's graph spectrum has no
        ``n_neighbors``): those are compared. The number of eigenvalues is not.

        Parameters
        ----------
        spectrum : Spectrum
            A computed spectrum.

        Returns
        -------
        bool
            True when the operator is the same and every parameter the spectrum records has this
            request's value.

        Examples
        --------
        >>> import specdesc
        >>> from specdesc.mesh.shapes import icosphere
        >>> s = specdesc.compute_spectrum(icosphere(1), "graph", n_nonzero=3, t_rule="median", cache=False)
        >>> SpectrumRequest.make("graph", {"t_rule": "median", "n_neighbors": 6}, n_nonzero=20).matches(s)
        True
        >>> SpectrumRequest.make("graph", n_nonzero=3).matches(s)  # t_rule differs
        False
        """
        if spectrum.operator != self.operator:
            return False
        mine = dict(self.params)
        return all(k in mine and mine[k] == _freeze(v) for k, v in (spectrum.params or {}).items())

    def __str__(self) -> str:
        vec = f", {self.n_vectors} eigenvectors" if self.n_vectors else ""
        return f"{self.spec}: {self.n_nonzero} eigenvalues{vec}"


@dataclass(frozen=True)
class ShapeRequest:
    """What a descriptor that reads the shape itself (Isomap: geodesics over an operator's neighbourhood)
    needs: the shape, and the operator spec whose neighbourhood it uses. :func:`serve` hands it the shape.

    Parameters
    ----------
    spec : OperatorSpec
        The operator (and its resolved parameters) whose neighbourhood the descriptor uses.

    Examples
    --------
    >>> from specdesc.operators import OperatorSpec
    >>> req = ShapeRequest(OperatorSpec.make("graph", {"n_neighbors": 8}))
    >>> req.operator, req.operator_params["n_neighbors"]
    ('graph', 8)
    """

    spec: OperatorSpec

    @property
    def operator(self) -> str:
        """The operator's registry name (``spec.name``)."""
        return self.spec.name

    @property
    def operator_params(self) -> dict[str, Any]:
        """The resolved parameters as a new dict (``spec.parameters``)."""
        return self.spec.parameters

    def __str__(self) -> str:
        return f"the shape itself (over {self.spec}'s neighbourhood)"


def serve(shape, requests: list, *, cache: CacheArg = True, check: bool = False,
          prefetch: list[SpectrumRequest] | None = None, errors: str = "raise") -> list:
    """What each request needs of one shape: the Spectrum of a :class:`SpectrumRequest` (one solve per
    operator spec, :func:`solve_requests`), the shape itself for a :class:`ShapeRequest`. The one
    dispatch of the notebook API, the batch pipeline and the contract check.

    Parameters
    ----------
    shape : Mesh or PointCloud
        The shape.
    requests : list of SpectrumRequest or ShapeRequest
        What each consumer needs.
    cache : bool, str, os.PathLike, SpectrumCache or None, default True
        As for :func:`~specdesc.spectrum.compute.compute_spectrum`.
    check : bool, default False
        As for :func:`~specdesc.spectrum.compute.compute_spectrum`.
    prefetch : list of SpectrumRequest, optional
        As for :func:`solve_requests`.
    errors : {"raise", "return"}, default "raise"
        As for :func:`solve_requests`.

    Returns
    -------
    list
        One item per request, in order: a Spectrum (or, with ``errors="return"``, the exception of its
        failed solve) for a SpectrumRequest, ``shape`` itself (as given, not cleaned) for a ShapeRequest.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> mesh = icosphere(1)
    >>> req = SpectrumRequest.make("cotangent", n_nonzero=4)
    >>> spectrum, same = serve(mesh, [req, ShapeRequest(req.spec)], cache=False)
    >>> spectrum.n_nonzero, same is mesh
    (4, True)
    """
    spectral = [r for r in requests if isinstance(r, SpectrumRequest)]
    solved = iter(solve_requests(shape, spectral, cache=cache, check=check, prefetch=prefetch, errors=errors))
    return [next(solved) if isinstance(r, SpectrumRequest) else shape for r in requests]


def solve_requests(mesh, requests: list[SpectrumRequest], *, cache: CacheArg = True, check: bool = False,
                   prefetch: list[SpectrumRequest] | None = None, errors: str = "raise") -> list[Spectrum]:
    """The spectrum serving each request, one solve per (operator, parameters) group.

    A shared solve never fails a request that could be served alone: when the solve sized for the
    group (and the prefetch) fails, a mesh too small for the largest need say, the group is solved
    again for smaller needs, largest first, and each request gets the first spectrum that covers
    it, or the error of the solve sized for its own need.

    Parameters
    ----------
    mesh : Mesh or PointCloud
        The shape.
    requests : list of SpectrumRequest
        What each consumer needs.
    cache : bool, str, os.PathLike, SpectrumCache or None, default True
        As for :func:`~specdesc.spectrum.compute.compute_spectrum`.
    check : bool, default False
        As for :func:`~specdesc.spectrum.compute.compute_spectrum`.
    prefetch : list of SpectrumRequest, optional
        Further needs added to the solve of their group when it runs anyway, so that the cache then
        serves other consumers later (other jobs of a sweep). Requests of groups that nothing in
        ``requests`` asks for are not solved.
    errors : {"raise", "return"}, default "raise"
        ``"return"`` puts the exception of a failed group in place of its spectrum, so that one
        operator failing does not stop the others.

    Returns
    -------
    list of Spectrum (or exceptions)
        One per request, in order; requests of one group share one (which may hold more eigenpairs than
        a request asked for).

    Raises
    ------
    SpecdescError
        With ``errors="raise"``, the first failure (by group, in the order the groups first appear).
        Other exceptions of a solve are raised (or returned) likewise.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> small = SpectrumRequest.make("cotangent", n_nonzero=4)
    >>> more = SpectrumRequest.make("cotangent", n_nonzero=8, n_vectors=2)
    >>> too_many = SpectrumRequest.make("cotangent", n_nonzero=100)  # the mesh has 42 vertices
    >>> out = solve_requests(icosphere(1), [small, more, too_many], cache=False, errors="return")
    >>> out[0] is out[1], out[0].k, out[0].n_vectors
    (True, 9, 3)
    >>> print(out[2])
    icosphere1: asked for 100 nonzero eigenvalues (+1 zero modes), but the mesh has only 42 vertices after cleaning
    """
    groups: dict[tuple, list[int]] = {}
    for i, r in enumerate(requests):
        groups.setdefault(r.group, []).append(i)
    result: list[Any] = [None] * len(requests)
    for key, idx in groups.items():
        members = [requests[i] for i in idx]
        extra = [r for r in prefetch or [] if r.group == key]
        for i, spec in zip(idx, _serve_group(mesh, members, extra, cache, check)):
            if isinstance(spec, BaseException) and errors != "return":
                raise spec
            result[i] = spec
    return result


def _covers(have: tuple[int, int], need: tuple[int, int]) -> bool:
    return have[0] >= need[0] and have[1] >= need[1]


def _serve_group(mesh, members: list[SpectrumRequest], extra: list[SpectrumRequest], cache, check) -> list:
    """One spectrum (or exception) per member of a group: one solve sized for the whole group and the
    prefetch when it succeeds; when it fails, solves for smaller needs, largest first, so that every
    member that can be served alone is (its own failure is the only one it is given)."""
    need = [(r.n_nonzero, r.n_vectors) for r in members]
    own = (max(n for n, _ in need), max(v for _, v in need))
    grown = (max([own[0]] + [r.n_nonzero for r in extra]), max([own[1]] + [r.n_vectors for r in extra]))
    out: list[Any] = [None] * len(members)
    tried = set()
    # the prefetch-enlarged solve, then the group's, then each remaining member's own need, largest first
    plan = [grown, own] + sorted(set(need), reverse=True)
    for size in plan:
        todo = [j for j, n in enumerate(need) if out[j] is None and _covers(size, n)]
        if size in tried or not todo:
            continue
        tried.add(size)
        try:
            spec = _solve(mesh, members[0], size, cache, check)
        except SpecdescError as exc:
            if size != grown or grown != own:
                log.info("%s: a solve for %d eigenvalues (%d vectors) failed (%s); trying smaller ones", mesh.name,
                         size[0], size[1], exc.fault)
            for j in todo:
                if need[j] == size:  # a member's own need failed: that is its answer
                    out[j] = exc
            continue
        except Exception as exc:  # not a fault of the size: every member it covers fails with it
            for j in todo:
                out[j] = exc
            continue
        for j in todo:
            out[j] = spec
    return out


def _solve(mesh, req: SpectrumRequest, need: tuple[int, int], cache, check) -> Spectrum:
    n_nonzero, n_vectors = need
    return compute_spectrum(mesh, req.spec, n_nonzero=n_nonzero, vectors=n_vectors, cache=cache, check=check)

