"""The one-call API for notebooks: ``describe`` and ``describe_many``.

(Spectra themselves: ``specdesc.compute_spectrum``.)
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Any, Iterable, Mapping

import numpy as np

from .descriptors.base import Descriptor, build_descriptor, descriptor_labels
from .errors import SpecdescError
from .spectrum.compute import CacheArg, as_shape
from .spectrum.request import serve


def describe(mesh_or_path, descriptor: str | Descriptor = "lesi", *, cache: CacheArg = True,
             check: bool = False, **params: Any) -> np.ndarray:
    """One descriptor of one mesh, point cloud or file.

    Parameters
    ----------
    mesh_or_path : Mesh, PointCloud or path
    descriptor : str or Descriptor, default "lesi"
        A registry name (``specdesc.DESCRIPTORS.names()``) or an instance.
    cache : bool, path or SpectrumCache, default True
        The spectrum cache (True: ``$SPECDESC_CACHE`` or ``~/.cache/specdesc``; False: none).
    check : bool, default False
        Verify the eigenvalue count by Sylvester's law of inertia.
    **params
        The descriptor's parameters, e.g. ``n_eigs=20, normalize=False``, and the operator axis:
        ``operator="robust"``, ``operator_params={"mass": "barycentric"}``.

    Returns
    -------
    (d,) float64 array

    Examples
    --------
    >>> specdesc.describe("cat0.off", "shapedna", operator="robust")     # doctest: +SKIP
    >>> specdesc.describe("cat0.off", "lesi", operator="cotangent")      # doctest: +SKIP
    """
    d = build_descriptor(descriptor, **params)
    return describe_many(mesh_or_path, [d], cache=cache, check=check)[d.name]


def describe_many(mesh_or_path, descriptors: Iterable[str | Descriptor] | Mapping[str, str | Descriptor], *,
                  cache: CacheArg = True, check: bool = False) -> "OrderedDict[str, np.ndarray]":
    """Several descriptors of one mesh or point cloud, each operator solved once.

    Descriptors reading the same operator with the same parameters share one eigen-solve, sized
    for the most eigenpairs any of them needs (with eigenvectors if any needs them). Sharing never
    fails a descriptor that could be described alone; a descriptor that cannot be is named in the
    error.

    Parameters
    ----------
    mesh_or_path : Mesh, PointCloud or path
        The shape, or a file read with :func:`specdesc.read_shape`.
    descriptors : list of names/instances, or a mapping label -> name/instance
        Labels default to the registry names (a repeated name gets ``#2``, ``#3``...). A single
        name or instance is taken as a list of one.
    cache : bool, path or SpectrumCache, default True
        The spectrum cache (True: ``$SPECDESC_CACHE`` or ``~/.cache/specdesc``; False or None: none).
    check : bool, default False
        Verify the eigenvalue count by Sylvester's law of inertia.

    Returns
    -------
    OrderedDict of str to (d,) float64 array
        Label -> descriptor vector, in the order given.

    Raises
    ------
    SpecdescError
        A bad descriptor parameter (before the shape is read), a shape that is neither a mesh, a point
        cloud nor a readable file, an operator that refuses the kind of shape, or a spectrum that cannot
        be computed (among several descriptors, the message starts with the label of the one that failed).

    See Also
    --------
    describe : One descriptor.

    Examples
    --------
    >>> import specdesc
    >>> from specdesc.mesh.shapes import icosphere
    >>> out = specdesc.describe_many(icosphere(1), ["shapedna", "lesi", "shapedna"], cache=False)
    >>> [(label, x.shape) for label, x in out.items()]
    [('shapedna', (33,)), ('lesi', (33,)), ('shapedna#2', (33,))]
    >>> out = specdesc.describe_many(icosphere(1), {"dna5": specdesc.build_descriptor("shapedna", n_eigs=5)},
    ...                              cache=False)
    >>> out["dna5"].shape
    (5,)

    A descriptor that cannot be served is named:

    >>> try:
    ...     specdesc.describe_many(icosphere(1), ["lesi", specdesc.build_descriptor("shapedna", n_eigs=500)],
    ...                            cache=False)
    ... except specdesc.SpecdescError as e:
    ...     print(e)
    icosphere1: shapedna: asked for 500 nonzero eigenvalues (+1 zero modes), but the mesh has only 42 vertices
    after cleaning
    """
    items = descriptor_labels(descriptors)
    requests = [d.request() for _, d in items]  # every parameter checked before the mesh is read
    mesh = as_shape(mesh_or_path)
    for label, d in items:  # an operator that refuses the kind of shape, or a parameter it would ignore
        try:
            d.check_kind(getattr(mesh, "kind", "mesh"))
        except SpecdescError as exc:
            raise SpecdescError(f"{label}: {exc.fault}" if len(items) > 1 else exc.fault, mesh.name) from None
    out: OrderedDict[str, np.ndarray] = OrderedDict()
    for (label, d), spec in zip(items, serve(mesh, requests, cache=cache, check=check, errors="return")):
        if isinstance(spec, SpecdescError):  # among several, the descriptor that could not be served, by name
            raise (SpecdescError(f"{label}: {spec.fault}", spec.source) if len(items) > 1 else spec) from spec
        if isinstance(spec, BaseException):
            raise spec
        out[label] = d(spec)
    return out


def signature(mesh_or_path, descriptor: str | Descriptor = "hks", *, cache: CacheArg = True, check: bool = False,
              **params: Any) -> np.ndarray:
    """A pointwise signature (HKS, WKS, SI-HKS or any :class:`~specdesc.descriptors.signatures.PointSignature`)
    at every vertex of a mesh (every point of a cloud), for plotting on the surface or pointwise use.

    Parameters
    ----------
    mesh_or_path : Mesh, PointCloud or path
    descriptor : str or Descriptor, default "hks"
    cache, check, **params
        As for :func:`describe`: ``n_eigs=15, t_min=0.003``, ``operator="robust"``.

    Returns
    -------
    (n_verts, n_values) float64
        One row per vertex (point) of the shape as given, in its order; a vertex that cleaning removed
        (unreferenced, welded onto another, a duplicate point) gets the row of the vertex it became, or
        NaN where it was dropped.

    Examples
    --------
    >>> h = specdesc.signature("cat0.off", "hks", n_times=3)       # doctest: +SKIP
    >>> h.shape                                                      # doctest: +SKIP
    (27894, 3)
    """
    from .descriptors.signatures import PointSignature
    from .mesh.clean import clean_shape
    from .operators import get_operator

    d = build_descriptor(descriptor, **params)
    if not isinstance(d, PointSignature):
        raise SpecdescError(f"{d.name or type(d).__name__} is a global descriptor, not a pointwise signature "
                            f"(those are: hks, wks, sihks, or a PointSignature of your own)")
    req = d.request()
    shape = as_shape(mesh_or_path)
    spec = serve(shape, [req], cache=cache, check=check)[0]
    values = np.asarray(d.pointwise(spec), dtype=np.float64)
    _, report = clean_shape(shape, drop_zero_area=get_operator(req.operator).drop_zero_area)
    vmap = report.vertex_map
    out = np.full((len(vmap), values.shape[1]), np.nan)
    kept = vmap >= 0
    out[kept] = values[vmap[kept]]
    return out
