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
    """A random proper rotation (3, 3), reproducible by seed.

    The QR decomposition of a Gaussian matrix, signs fixed so that the draw is uniform over rotations,
    and one axis flipped when needed so that the determinant is +1 (no reflection).

    Parameters
    ----------
    seed : int
        The seed of :func:`numpy.random.default_rng`.

    Returns
    -------
    (3, 3) float64 array
        An orthogonal matrix of determinant 1.

    Examples
    --------
    >>> R = random_rotation(0)
    >>> R.shape, bool(np.allclose(R @ R.T, np.eye(3))), round(float(np.linalg.det(R)), 6)
    ((3, 3), True, 1.0)
    >>> bool(np.array_equal(R, random_rotation(0)))
    True
    """
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def moved(mesh: Mesh | PointCloud, seed: int = 1) -> Mesh | PointCloud:
    """``mesh`` (or a point cloud, its normals turned too) under a random rotation and translation.

    The rotation is :func:`random_rotation` of ``seed``, about the origin; the translation is always
    ``(3, -2, 0.5)``. Faces and names are kept.

    Parameters
    ----------
    mesh : Mesh or PointCloud
        The shape.
    seed : int, default 1
        The rotation's seed.

    Returns
    -------
    Mesh or PointCloud
        The moved shape, of the same kind.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> ball = icosphere(1)
    >>> m = moved(ball)
    >>> m
    Mesh(n_verts=42, n_faces=80 triangles, name='icosphere1')
    >>> (m.verts.mean(axis=0) - ball.verts.mean(axis=0)).round(6).tolist()  # the centre moves; the shape does not
    [3.0, -2.0, 0.5]
    """
    R = random_rotation(seed)
    if isinstance(mesh, PointCloud):
        nr = None if mesh.normals is None else mesh.normals @ R.T
        return PointCloud(mesh.points @ R.T + np.array([3.0, -2.0, 0.5]), nr, name=mesh.name)
    return mesh.with_verts(mesh.verts @ R.T + np.array([3.0, -2.0, 0.5]))


def renumbered(mesh: Mesh | PointCloud, seed: int = 2) -> Mesh | PointCloud:
    """``mesh`` with its vertices and faces in a random order and each face's corners rotated (a point
    cloud: its points in a random order).

    The surface is the same (the corner rotation keeps each face's orientation); only the numbering
    changes, so that a descriptor's invariance to it can be checked.

    Parameters
    ----------
    mesh : Mesh or PointCloud
        The shape.
    seed : int, default 2
        The seed of the permutations.

    Returns
    -------
    Mesh or PointCloud
        The renumbered shape, of the same kind and size.

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import icosphere
    >>> ball = icosphere(1)
    >>> shuffled = renumbered(ball)
    >>> shuffled.n_verts, bool(np.array_equal(shuffled.verts, ball.verts))
    (42, False)
    >>> bool(np.allclose(describe(shuffled, "shapedna", cache=False), describe(ball, "shapedna", cache=False)))
    True
    """
    rng = np.random.default_rng(seed)
    perm = rng.permutation(mesh.n_verts)
    if isinstance(mesh, PointCloud):
        return mesh.select(perm)
    inv = np.argsort(perm)
    if getattr(mesh, "kind", None) == "tetmesh":  # a solid: its tetrahedra renumbered and reordered
        from .mesh.tetmesh import TetMesh

        tets = inv[mesh.tets][:, [1, 2, 0, 3]]
        return TetMesh(mesh.verts[perm], tets[rng.permutation(len(tets))], name=mesh.name)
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

    ``cls``, the first argument, is the class itself (not an instance), built here from its defaults
    and ``params``.

    Parameters
    ----------
    operators : iterable of str, optional
        Operators to check on; default every registered one the class accepts with ``params``
        (:meth:`Descriptor.operators`). Refusing an operator must happen in :meth:`request`.
    mesh : Mesh, optional
        The test shape; default a closed, asymmetric 642-vertex blob. A solid's operator (``volume``) is
        checked on the coarse tetrahedral mesh of its solid (``edge_length=2``), moved and renumbered as a
        solid: the mesher itself is not equivariant to rounding.
    params : dict, optional
        Non-default parameters to check the descriptor with.
    pointcloud : PointCloud or bool, default True
        Also check on a point cloud, with every operator of ``operators`` that accepts one: the
        cloud given, or (True) 1,500 uniform samples of ``mesh``; False: meshes only.

    Returns
    -------
    dict of str to (d,) float64 array
        Operator -> the descriptor vector of ``mesh``, and ``"operator@pointcloud"`` -> that of the
        point cloud.

    Raises
    ------
    AssertionError
        ``cls`` is not a Descriptor subclass, accepts no operator, or breaks a promise (the message
        names it).

    Examples
    --------
    >>> from specdesc import DESCRIPTORS
    >>> from specdesc.mesh.shapes import icosphere
    >>> out = check_descriptor(DESCRIPTORS.get("shapedna"), operators=["cotangent"], mesh=icosphere(2),
    ...                        pointcloud=False)
    >>> {op: x.shape for op, x in out.items()}
    {'cotangent': (33,)}
    >>> try:
    ...     check_descriptor(int)
    ... except AssertionError as e:
    ...     print(e)
    <class 'int'> is not a specdesc.Descriptor subclass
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
    out = {op: _check_on(cls, op, params, _solid_for(op, mesh)) for op in operators}
    if pointcloud is not False and pointcloud is not None:
        cloud = pointcloud if isinstance(pointcloud, PointCloud) else \
            sample_points(mesh, 1500, seed=0).renamed(f"{mesh.name or 'mesh'} (1500 points)")
        for op in operators:
            if "pointcloud" in get_operator(op).kinds:
                out[f"{op}@pointcloud"] = _check_on(cls, op, params, cloud)
    return out


def _solid_for(op: str, mesh: Mesh):
    """``mesh`` itself, or for a solid's operator (``dim`` 3) the coarse tetrahedral mesh of its solid: a mesher
    is not equivariant to rounding, so the invariances are checked on one solid, moved and renumbered."""
    if get_operator(op).dim != 3 or getattr(mesh, "kind", "mesh") != "mesh":
        return mesh
    from .mesh.tetrahedralize import tetrahedralize

    return tetrahedralize(mesh, edge_length=2.0, cache=False)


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


def _fitted_for(d, where: str, mesh: Mesh | PointCloud):
    """``d`` fitted on the samples of three copies of ``mesh`` (itself, moved, renumbered), after checking
    what a fitted descriptor promises: it refuses to describe before a fit, and its fit is deterministic
    for its seed and does not depend on the training shapes' order."""
    spec = _spectrum(mesh, d)
    try:
        d(spec)
    except SpecdescError:
        pass
    else:
        raise AssertionError(f"{where}: a fitted descriptor must raise SpecdescError before it is fitted")
    sampler = d.sampler()
    samples = [sampler(_spectrum(m, d)) for m in (mesh, moved(mesh), renumbered(mesh))]
    if not all(np.array_equal(a, b) for a, b in zip(samples, [sampler(_spectrum(m, d)) for m in
                                                          (mesh, moved(mesh), renumbered(mesh))])):
        raise AssertionError(f"{where}: its training sample is not deterministic")
    first = d.unfitted().fit(samples).state_digest()
    if d.unfitted().fit(samples).state_digest() != first:
        raise AssertionError(f"{where}: two fits on the same training shapes differ (is the fit seeded?)")
    if d.unfitted().fit(samples[::-1]).state_digest() != first:
        raise AssertionError(f"{where}: the fit depends on the order of the training shapes")
    return d.unfitted().fit(samples)


def _check_on(cls, op: str, params: dict, mesh: Mesh | PointCloud) -> np.ndarray:
    d = cls(**{**params, "operator": op})
    where = f"{cls.__name__} on {op!r}" + (" (a point cloud)" if mesh.kind == "pointcloud" else "")
    if getattr(d, "needs_fit", False):
        d = _fitted_for(d, where, mesh)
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


# --- operators, datasets and transformations ----------------------------------------------------------


def _spectrum_of(A, B, k: int = 12) -> np.ndarray:
    import scipy.linalg as sla

    return sla.eigh(A.toarray(), B.toarray(), eigvals_only=True, subset_by_index=[0, k - 1])


def check_operator(name: str, *, mesh: Mesh | None = None, params: dict | None = None,
                   pointcloud: PointCloud | bool | None = True) -> dict[str, tuple]:
    """Check that the registered operator ``name`` keeps the contract; raise AssertionError if not.

    On a mesh (default: a closed, asymmetric 642-vertex blob) and, when the operator takes one, a point
    cloud of it: ``(A, B)`` are sparse, square, of one size per vertex or point, finite, symmetric; ``B`` is
    positive definite and ``A`` positive semidefinite (the smallest generalized eigenvalue is 0 to
    round-off, and there is one zero per connected component); the spectrum is the same twice, after a
    rigid motion and after a renumbering of the vertices (to 1e-8 relative); a kind of shape the operator
    does not take is refused with a :class:`~specdesc.SpecdescError` naming what to use instead; and its
    parameters' defaults live in its signature (every one of them given explicitly changes nothing). A
    solid's operator (``dim`` 3, such as ``volume``) is held to all of it on the mesh's tetrahedralization
    (kind ``tetmesh``); on the mesh itself only to square matrices of at least one row per vertex (the
    mesher's output moves with rounding when the surface moves).

    Parameters
    ----------
    name : str
        A registered operator.
    mesh : Mesh, optional
    params : dict, optional
        Non-default parameters to check it with.
    pointcloud : PointCloud or bool, default True
        Also check on this cloud (True: 1,500 uniform samples of ``mesh``) when the operator takes one.

    Returns
    -------
    dict
        kind -> ``(A, B)`` of the shapes checked.

    Raises
    ------
    AssertionError
        Naming the part of the contract that does not hold.

    Examples
    --------
    >>> from specdesc.mesh.shapes import blob
    >>> from specdesc.mesh.sampling import sample_points
    >>> small = blob(2, seed=1)
    >>> sorted(check_operator("graph", mesh=small, pointcloud=sample_points(small, 300, seed=0)))
    ['mesh', 'pointcloud']
    """
    from scipy.sparse import issparse

    op = get_operator(name)
    params = dict(params or {})
    mesh = mesh if mesh is not None else blob(3, seed=1).renamed("check_operator_blob")
    shapes = {"mesh": mesh}
    if pointcloud is not False and pointcloud is not None:
        shapes["pointcloud"] = pointcloud if isinstance(pointcloud, PointCloud) else sample_points(mesh, 1500, seed=0)
    if "tetmesh" in op.kinds:  # a solid's operator: on the mesh's solid, meshed once
        from .mesh.tetrahedralize import tetrahedralize

        shapes["tetmesh"] = tetrahedralize(mesh, edge_length=2.0, cache=False)  # coarse: dense eigenproblems
    out = {}
    for kind, shape in shapes.items():
        if kind not in op.kinds:
            try:
                op(shape, **params)
            except SpecdescError as exc:
                assert "operator" in str(exc), f"{name} refuses a {kind} without naming an operator to use: {exc}"
                continue
            raise AssertionError(f"{name} does not declare {kind}s but assembled one")
        A, B = op(shape, **params)
        n = shape.n_points if kind == "pointcloud" else len(shape.verts)
        if op.dim == 3 and kind == "mesh":
            # the unknowns are the solid's vertices (a lattice's need not include the surface's), made by a mesher
            # that is not equivariant to rounding (a moved surface meshes a little differently): the tetmesh kind is
            # held to the contract instead
            assert issparse(A) and A.shape == B.shape and A.shape[0] > 4, f"{name}: A and B do not match ({A.shape})"
            out[kind] = (A, B)
            continue
        for what, M in (("A", A), ("B", B)):
            assert issparse(M) and M.shape == (n, n), f"{name}: {what} is not a sparse {n} x {n} matrix ({M.shape})"
            assert np.isfinite(M.data).all(), f"{name}: {what} has entries that are not finite"
            asym = abs(M - M.T).max() if M.nnz else 0.0
            assert asym <= 1e-10 * (abs(M).max() or 1.0), f"{name}: {what} is not symmetric ({asym:.2g})"
        try:
            np.linalg.cholesky(B.toarray())
        except np.linalg.LinAlgError:
            raise AssertionError(f"{name}: B is not positive definite on the {kind}") from None
        w = _spectrum_of(A, B)
        scale = float(abs(w).max()) or 1.0
        assert w[0] > -1e-8 * scale, f"{name}: A is not positive semidefinite (eigenvalue {w[0]:.3g})"
        if kind == "tetmesh" and params.get("boundary") == "dirichlet":
            checks = (("the same input again", shape), ("a rigid motion", moved(shape)))  # interior order: its own
        else:
            checks = (("the same input again", shape), ("a rigid motion", moved(shape)),
                      ("a renumbering", renumbered(shape)))
        for label, other in checks:
            w2 = _spectrum_of(*op(other, **params))
            err = float(np.max(np.abs(w2 - w)) / scale)
            assert err <= 1e-8, f"{name}: the spectrum changes under {label} on the {kind} ({err:.2g})"
        explicit = {k: v for k, v in op.resolve(params, kind).items()}
        w3 = _spectrum_of(*op(shape, **explicit))
        assert np.allclose(w3, w, rtol=1e-10, atol=1e-12 * scale), f"{name}: its defaults given explicitly change it"
        out[kind] = (A, B)
    assert out, f"{name} takes neither a mesh nor a point cloud"
    return out


def check_dataset(name: str, **params) -> list:
    """Check that the registered dataset ``name``, built from ``params``, keeps the contract; raise
    AssertionError if not.

    Its records are a non-empty list of :class:`~specdesc.datasets.base.ShapeRecord` with unique names and
    string labels, the same each time they are asked for and after a pickling round trip (workers receive
    the dataset pickled); ``classes`` are the labels' distinct values; every record loads to a Mesh or a
    PointCloud (no dataset holds every shape in memory: they are loaded on demand); ``classes=[one]``
    keeps exactly that class's records; a parameter it does not have is refused by name.

    Parameters
    ----------
    name : str
        A registered dataset.
    **params
        Its parameters.

    Returns
    -------
    list of ShapeRecord
        The records.

    Raises
    ------
    AssertionError
        Naming the part of the contract that does not hold.

    Examples
    --------
    >>> len(check_dataset("synthetic", n_classes=2, per_class=2))
    4
    """
    from .datasets import build_dataset
    from .datasets.base import ShapeRecord

    ds = build_dataset(name, **params)
    recs = ds.records()
    assert isinstance(recs, list) and recs, f"dataset {name!r} has no records"
    assert all(isinstance(r, ShapeRecord) for r in recs), f"dataset {name!r}: records are not ShapeRecords"
    names = [r.name for r in recs]
    assert len(set(names)) == len(names), f"dataset {name!r}: record names are not unique"
    assert all(isinstance(r.label, str) and r.label for r in recs), f"dataset {name!r}: a label is not a string"
    assert ds.records() == recs, f"dataset {name!r}: the records change from one call to the next"
    again = pickle.loads(pickle.dumps(ds))
    assert again.records() == recs, f"dataset {name!r}: a pickled copy has other records"
    assert sorted(ds.classes) == sorted({r.label for r in recs}), f"dataset {name!r}: classes are not the labels"
    for r in recs:
        shape = ds.load(r)
        assert isinstance(shape, (Mesh, PointCloud)), f"dataset {name!r}: {r.name} loads as {type(shape).__name__}"
    one = recs[0].label
    kept = build_dataset(name, **{**params, "classes": [one]}).records()
    assert kept == [r for r in recs if r.label == one], f"dataset {name!r}: classes=[{one!r}] does not keep that class"
    try:
        build_dataset(name, **params, no_such_parameter_of_any_dataset=1)
    except SpecdescError as exc:
        assert "no_such_parameter_of_any_dataset" in str(exc), f"dataset {name!r}: an unknown parameter is not named"
    else:
        raise AssertionError(f"dataset {name!r} accepts a parameter it does not have")
    return recs


def check_transformation(name: str, *, mesh: Mesh | None = None, params: dict | None = None) -> dict:
    """Check that the registered transformation ``name`` keeps the contract; raise AssertionError if not.

    It takes a ``seed`` (the registry refuses one that does not); on a mesh (default: a closed,
    asymmetric 2,562-vertex blob) it returns a Mesh or a PointCloud, the same for the same seed, and
    leaves its input as it was; one that takes ``strength`` does so at strengths 1 to 5, each either made
    or refused with a :class:`~specdesc.SpecdescError` (a promise it cannot keep on this shape), at least
    one made, and refuses a strength outside 1..5.

    Parameters
    ----------
    name : str
        A registered transformation.
    mesh : Mesh, optional
        The shape to transform (default: the blob above).
    params : dict, optional
        Non-default parameters to check it with.

    Returns
    -------
    dict
        setting -> the transformed shape (or the refusal's message).

    Raises
    ------
    AssertionError
        Naming the part of the contract that does not hold.

    Examples
    --------
    >>> made = check_transformation("noise")
    >>> len(made)  # strengths 1 to 5
    5
    """
    from .perturbations import PERTURBATIONS, perturb

    func = PERTURBATIONS.get(name)
    params = dict(params or {})
    mesh = mesh if mesh is not None else blob(4, seed=1).renamed("check_transformation_blob")
    before = (mesh.verts.copy(), mesh.faces.copy())
    takes = PERTURBATIONS.parameters(name)
    settings = [{**params, "strength": s} for s in (1, 2, 3, 4, 5)] if "strength" in takes else [params]
    out, made = {}, 0
    for setting in settings:
        key = ", ".join(f"{k}={v}" for k, v in setting.items()) or "defaults"
        try:
            a = perturb(mesh, name, seed=3, **setting)
        except SpecdescError as exc:
            out[key] = str(exc)
            continue
        assert isinstance(a, (Mesh, PointCloud)), f"{name} ({key}) returns {type(a).__name__}, not a shape"
        b = perturb(mesh, name, seed=3, **setting)
        assert a == b, f"{name} ({key}) gives another shape for the same seed"
        out[key], made = a, made + 1
    assert made, f"{name} refused every setting on the test mesh: {out}"
    assert np.array_equal(mesh.verts, before[0]) and np.array_equal(mesh.faces, before[1]), \
        f"{name} changed its input mesh"
    if "strength" in takes:
        for bad in (0, 6):
            try:
                func(mesh, seed=0, **{**params, "strength": bad})
            except SpecdescError:
                continue
            raise AssertionError(f"{name} accepts strength {bad} (strengths are 1..5)")
    return out
