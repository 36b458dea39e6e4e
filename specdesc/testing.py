"""The public descriptor contract check, for plugin authors (in the spirit of scikit-learn's
``check_estimator``).

    from specdesc.testing import check_descriptor
    check_descriptor(MyDescriptor)          # raises AssertionError naming the broken promise

It builds the descriptor from its defaults and, on every registered operator it accepts (and again on
a point cloud for every operator that takes one), checks:
parameters stored verbatim, ``repr``, equality, hashing and pickling; a finite float vector of the
documented length (:meth:`~specdesc.Descriptor.n_features`); the same vector twice; invariance to
a rigid motion and to a renumbering of the vertices or points (to the class's ``rtol``); a clear
:class:`~specdesc.SpecdescError` for a bad ``n_eigs``, for a value of the wrong type for a
boolean or choice parameter (``normalize="no"``), and for a spectrum holding too few
eigenpairs. It needs no configuration file and nothing from this repository: a descriptor
registered by entry point is checked the same way.
"""

from __future__ import annotations

import inspect
import pickle
import typing
from dataclasses import replace
from typing import Iterable

import numpy as np

from .descriptors.base import Descriptor
from .errors import SpecdescError
from .mesh.core import Mesh
from .mesh.pointcloud import PointCloud
from .mesh.sampling import sample_points
from .mesh.shapes import blob
from .operators import get_operator
from .registry import parameter_types
from .spectrum.request import serve


def random_rotation(seed: int) -> np.ndarray:
    """A random proper rotation (3, 3), reproducible by seed."""
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def moved(mesh: Mesh | PointCloud, seed: int = 1) -> Mesh | PointCloud:
    """``mesh`` (or a point cloud, its normals turned too) under a random rotation and translation."""
    R = random_rotation(seed)
    if isinstance(mesh, PointCloud):
        nr = None if mesh.normals is None else mesh.normals @ R.T
        return PointCloud(mesh.points @ R.T + np.array([3.0, -2.0, 0.5]), nr, name=mesh.name)
    return mesh.with_verts(mesh.verts @ R.T + np.array([3.0, -2.0, 0.5]))


def renumbered(mesh: Mesh | PointCloud, seed: int = 2) -> Mesh | PointCloud:
    """``mesh`` with its vertices and faces in a random order and each face's corners rotated (a point
    cloud: its points in a random order)."""
    rng = np.random.default_rng(seed)
    perm = rng.permutation(mesh.n_verts)
    if isinstance(mesh, PointCloud):
        return mesh.select(perm)
    inv = np.argsort(perm)
    faces = inv[np.asarray(mesh.faces)][:, [1, 2, 0]]
    return Mesh(mesh.verts[perm], faces[rng.permutation(len(faces))], name=mesh.name)


def _spectrum(mesh: Mesh | PointCloud, d: Descriptor):
    """What ``d`` reads of ``mesh``, through the one dispatch the pipeline and the notebook API use."""
    return serve(mesh, [d.request()], cache=False)[0]


def _difference(a: np.ndarray, b: np.ndarray) -> float:
    """``max |a - b| / (|b| + max |b|)``: at most ``rtol`` when ``a`` is within ``rtol`` of ``b``
    relatively, or absolutely on the scale of ``b``'s largest entry."""
    return float(np.max(np.abs(a - b) / (np.abs(b) + max(float(np.abs(b).max()), 1e-300))))


def check_descriptor(cls: type, *, operators: Iterable[str] | None = None, mesh: Mesh | None = None,
                     params: dict | None = None, pointcloud: PointCloud | bool | None = True) -> dict[str, np.ndarray]:
    """Check that the Descriptor subclass ``cls`` keeps the contract; raise AssertionError if not.

    Parameters
    ----------
    cls : Descriptor subclass
    operators : iterable of str, optional
        Operators to check on; default every registered one the class accepts with ``params``
        (:meth:`Descriptor.operators`). Refusing an operator must happen in :meth:`request`.
    mesh : Mesh, optional
        The test shape; default a closed, asymmetric 642-vertex blob.
    params : dict, optional
        Non-default parameters to check the descriptor with.
    pointcloud : PointCloud or bool, default True
        Also check on a point cloud, with every operator of ``operators`` that accepts one: the
        cloud given, or (True) 1,500 uniform samples of ``mesh``; False: meshes only.

    Returns
    -------
    dict operator -> the descriptor vector of ``mesh``, and ``"operator@pointcloud"`` -> that of the
    point cloud.
    """
    if not (isinstance(cls, type) and issubclass(cls, Descriptor)):
        raise AssertionError(f"{cls!r} is not a specdesc.Descriptor subclass")
    params = dict(params or {})
    _check_parameters(cls, params)
    mesh = mesh if mesh is not None else blob(3, seed=1).renamed("check_descriptor_blob")
    if operators is None:
        operators = [op for op in cls.operators() if _accepts(cls, op, params)]
    operators = list(operators)
    if not operators:
        raise AssertionError(f"{cls.__name__} accepts no registered operator with parameters {params}")
    out = {op: _check_on(cls, op, params, mesh) for op in operators}
    if pointcloud is not False and pointcloud is not None:
        cloud = pointcloud if isinstance(pointcloud, PointCloud) else \
            sample_points(mesh, 1500, seed=0).renamed(f"{mesh.name or 'mesh'} (1500 points)")
        for op in operators:
            if "pointcloud" in get_operator(op).kinds:
                out[f"{op}@pointcloud"] = _check_on(cls, op, params, cloud)
    return out


def _accepts(cls, op, params) -> bool:
    try:
        cls(**{**params, "operator": op}).request()
    except SpecdescError:
        return False
    return True


def _check_parameters(cls, params) -> None:
    name = cls.__name__
    defaults = cls.defaults()
    missing = [k for k, v in defaults.items() if v is inspect.Parameter.empty]
    if missing:
        raise AssertionError(f"{name}: every parameter needs a default; {', '.join(missing)} has none")
    for shared in ("n_eigs", "operator", "operator_params"):
        if shared not in defaults:
            raise AssertionError(f"{name}: the constructor must take {shared!r} (the base class's parameters)")
    types_ = parameter_types(cls)
    for k, default in defaults.items():
        if isinstance(default, bool) and types_.get(k) is not bool:
            raise AssertionError(f"{name}: parameter {k} defaults to {default!r} but is not declared bool "
                                 f"(annotate it '{k}: bool = {default!r}')")
    try:
        d = cls()
    except SpecdescError as exc:
        raise AssertionError(f"{name} cannot be built with its own defaults: {exc}") from None
    if d.get_params() != defaults:
        raise AssertionError(f"{name}() stores {d.get_params()}, its signature says {defaults}: parameters "
                             f"must be stored verbatim (scikit-learn convention)")
    given = {**defaults, **params}
    d = cls(**given)
    for k, v in given.items():
        if getattr(d, k) is not v:
            raise AssertionError(f"{name}: parameter {k} is not stored verbatim (scikit-learn convention)")
    text = repr(d)
    if not text.startswith(name + "(") or any(f"{k}=" not in text for k in given):
        raise AssertionError(f"{name}: repr {text!r} should name the class and every parameter")
    twin = cls(**given)
    if not (d == twin and hash(d) == hash(twin)):
        raise AssertionError(f"{name}: two instances with the same parameters must be equal and hash alike")
    if d == cls(**{**given, "n_eigs": int(given["n_eigs"]) + 1}):
        raise AssertionError(f"{name}: instances with different parameters must differ")
    back = pickle.loads(pickle.dumps(d))
    if back != d or back.get_params() != d.get_params():
        raise AssertionError(f"{name}: a pickled copy must equal the original")
    if cls().set_params(**given) != d:
        raise AssertionError(f"{name}: set_params must store the values given")
    for bad in (0, -1, 2.5):
        try:
            cls(**{**given, "n_eigs": bad}).request()
        except SpecdescError:
            continue
        raise AssertionError(f"{name}(n_eigs={bad!r}).request() must raise SpecdescError")
    _check_declared_types(cls, given)


#: values of the wrong type for a declared bool (each truthy or falsy, none a bool)
NOT_BOOLS = ("no", "false", "none", 0, 1)


def _check_declared_types(cls, given: dict) -> None:
    """Every boolean and every choice parameter is declared as such and refuses other values.

    A parameter whose default is a bool must be annotated ``bool``; such a parameter must refuse
    strings and integers (``normalize="no"`` is truthy); a ``Literal[...]`` parameter must accept
    each of its choices and refuse anything else.
    """
    name = cls.__name__
    types_ = parameter_types(cls)
    for k, default in cls.defaults().items():
        hint = types_.get(k)
        if isinstance(default, bool) and hint is not bool:
            raise AssertionError(f"{name}: parameter {k} defaults to {default!r} but is not declared bool "
                                 f"(annotate it '{k}: bool = {default!r}')")
        if hint is bool:
            bads = NOT_BOOLS
        elif typing.get_origin(hint) is typing.Literal:
            for choice in typing.get_args(hint):
                try:
                    cls(**{**given, k: choice}).request()
                except SpecdescError as exc:
                    raise AssertionError(f"{name}: {k}={choice!r} is one of its declared choices but is refused: "
                                         f"{exc}") from None
            bads = ("not-a-choice", None)
        else:
            continue
        for bad in bads:
            try:
                cls(**{**given, k: bad}).request()
            except SpecdescError:
                continue
            raise AssertionError(f"{name}({k}={bad!r}).request() must raise SpecdescError: {k} is declared "
                                 f"{getattr(hint, '__name__', hint)}")


def _check_on(cls, op: str, params: dict, mesh: Mesh | PointCloud) -> np.ndarray:
    d = cls(**{**params, "operator": op})
    where = f"{cls.__name__} on {op!r}" + (" (a point cloud)" if mesh.kind == "pointcloud" else "")
    spec = _spectrum(mesh, d)
    evals = None if d.needs_shape else spec.evals.copy()
    x = d(spec)
    if not (isinstance(x, np.ndarray) and x.ndim == 1 and x.dtype == np.float64):
        raise AssertionError(f"{where}: must return a 1-D float64 array, got {type(x).__name__} "
                             f"{getattr(x, 'shape', '')}")
    if x.shape != (d.n_features(),):
        raise AssertionError(f"{where}: returned {x.shape[0]} values, n_features() says {d.n_features()}")
    if not np.isfinite(x).all():
        raise AssertionError(f"{where}: non-finite values {x}")
    if evals is not None and not np.array_equal(spec.evals, evals):
        raise AssertionError(f"{where}: compute() must not modify the spectrum")
    if not np.array_equal(d(spec), x) or not np.array_equal(d(_spectrum(mesh, d)), x):
        raise AssertionError(f"{where}: not deterministic")
    for what, other in (("a rigid motion", moved(mesh)), ("a renumbering of the vertices", renumbered(mesh))):
        what = what.replace("vertices", "points") if mesh.kind == "pointcloud" else what
        y = d(_spectrum(other, d))
        err = _difference(y, x)
        if not err <= d.rtol:
            raise AssertionError(f"{where}: not invariant to {what}: relative difference {err:.2e} > rtol {d.rtol:g}")
    if d.needs_shape:
        return x
    keep = spec.n_components + d.n_eigs_required() - 1  # one eigenpair fewer than it reads
    short = replace(spec, evals=spec.evals[:keep], evecs=None if spec.evecs is None else spec.evecs[:, :keep])
    try:
        d(short)
    except SpecdescError:
        pass
    else:
        raise AssertionError(f"{where}: a spectrum with too few eigenpairs must raise SpecdescError")
    return x
