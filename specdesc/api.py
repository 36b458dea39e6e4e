"""The one-call API for notebooks: ``describe``, ``describe_many``, ``spectrum``."""

from __future__ import annotations

from collections import OrderedDict
from typing import Any, Iterable, Mapping

import numpy as np

from .descriptors.base import DESCRIPTORS, Descriptor
from .errors import SpecdescError
from .spectrum.compute import CacheArg, as_mesh, compute_spectrum
from .spectrum.record import Spectrum


def build_descriptor(descriptor: str | Descriptor, **params: Any) -> Descriptor:
    """A Descriptor instance from a registry name (plus parameters) or an instance."""
    if isinstance(descriptor, Descriptor):
        if params:
            raise SpecdescError("pass parameters either to the descriptor instance or by name, not both")
        return descriptor
    cls = DESCRIPTORS.get(descriptor)
    bad = set(params) - set(cls.param_names())
    if bad:
        raise SpecdescError(
            f"descriptor {descriptor!r} has no parameter {', '.join(sorted(bad))}; "
            f"its parameters: {', '.join(f'{k}={v!r}' for k, v in cls.defaults().items())}"
        )
    return cls(**params)


def spectrum(mesh_or_path, operator: str = "cotangent", k: int = 35, vectors: bool = False, *,
             cache: CacheArg = True, check: bool = False, **operator_params: Any) -> Spectrum:
    """The ``k`` smallest eigenpairs (zero modes included) of an operator on a mesh or file.

    Parameters
    ----------
    mesh_or_path : Mesh or path
    operator : {"cotangent", "graph", "robust"}, default "cotangent"
    k : int, default 35
        Eigenvalues in all, the zero modes (one per connected component) included.
    vectors : bool, default False
    cache : bool, path or SpectrumCache, default True
    check : bool, default False
        Verify the count by Sylvester's law of inertia.
    **operator_params
        ``mass="voronoi"|"barycentric"|"full"`` for cotangent; ``t=`` for graph.

    Examples
    --------
    >>> s = specdesc.spectrum("cat0.off", k=10)     # doctest: +SKIP
    >>> s.evals, s.n_components                      # doctest: +SKIP
    """
    return compute_spectrum(as_mesh(mesh_or_path), operator, k=k, vectors=vectors, cache=cache, check=check,
                            **operator_params)


def describe(mesh_or_path, descriptor: str | Descriptor = "lesi", *, cache: CacheArg = True,
             check: bool = False, **params: Any) -> np.ndarray:
    """One descriptor of one mesh or file.

    Parameters
    ----------
    mesh_or_path : Mesh or path
    descriptor : str or Descriptor, default "lesi"
        A registry name (``specdesc.DESCRIPTORS.names()``) or an instance.
    cache, check
        As for :func:`spectrum`.
    **params
        The descriptor's parameters, e.g. ``n_eigs=20, normalize=False``.

    Returns
    -------
    (d,) float64 array
    """
    d = build_descriptor(descriptor, **params)
    return describe_many(mesh_or_path, [d], cache=cache, check=check)[d.name]


def describe_many(mesh_or_path, descriptors: Iterable[str | Descriptor] | Mapping[str, str | Descriptor], *,
                  cache: CacheArg = True, check: bool = False) -> "OrderedDict[str, np.ndarray]":
    """Several descriptors of one mesh, each operator solved once.

    Descriptors reading the same operator with the same parameters share one eigen-solve, sized
    for the most eigenpairs any of them needs (with eigenvectors if any needs them).

    Parameters
    ----------
    descriptors : list of names/instances, or a mapping label -> name/instance
        Labels default to the registry names (a repeated name gets ``#2``, ``#3``...).

    Returns
    -------
    OrderedDict label -> (d,) array, in the order given.
    """
    mesh = as_mesh(mesh_or_path)
    items = descriptor_labels(descriptors)
    spectra = solve_requests(mesh, [d for _, d in items], cache=cache, check=check)
    out: OrderedDict[str, np.ndarray] = OrderedDict()
    for (label, d), spec in zip(items, spectra):
        out[label] = d(spec)
    return out


def descriptor_labels(descriptors) -> list[tuple[str, Descriptor]]:
    """(label, Descriptor) pairs from a list or a mapping of names/instances."""
    if isinstance(descriptors, Mapping):
        return [(str(k), build_descriptor(v)) for k, v in descriptors.items()]
    if isinstance(descriptors, (str, Descriptor)):
        descriptors = [descriptors]
    items, seen = [], {}
    for x in descriptors:
        d = build_descriptor(x)
        seen[d.name] = seen.get(d.name, 0) + 1
        items.append((d.name if seen[d.name] == 1 else f"{d.name}#{seen[d.name]}", d))
    return items


def solve_requests(mesh, descriptors: list[Descriptor], *, cache: CacheArg = True, check: bool = False,
                   prefetch: list | None = None, errors: str = "raise") -> list[Spectrum]:
    """The spectrum each descriptor reads, one solve per (operator, parameters) group.

    ``prefetch``: further :class:`SpectrumRequest` objects whose needs are added to the solve of
    their group (so that the cache then serves descriptors computed later, in other runs).
    ``errors="return"`` puts the exception of a failed group's solve in place of its spectrum
    instead of raising it, so that one operator failing does not stop the others.
    """
    reqs = [d.request() for d in descriptors]
    groups: dict[tuple, list[int]] = {}
    for i, r in enumerate(reqs):
        groups.setdefault(r.group, []).append(i)
    result: list[Spectrum | None] = [None] * len(reqs)
    for (op, params), idx in groups.items():
        n = max(reqs[i].n_nonzero for i in idx)
        n_vec = max([reqs[i].n_nonzero for i in idx if reqs[i].vectors], default=0)
        if prefetch:
            n = max([n] + [r.n_nonzero for r in prefetch if r.group == (op, params)])
            n_vec = max([n_vec] + [r.n_nonzero for r in prefetch if r.group == (op, params) and r.vectors])
        try:
            spec = compute_spectrum(mesh, op, n_nonzero=n, vectors=n_vec, cache=cache, check=check, **dict(params))
        except Exception as exc:
            if errors != "return":
                raise
            spec = exc
        for i in idx:
            result[i] = spec
    return result  # type: ignore[return-value]
