"""The perturbation registry, what a transformation's strengths are, and how one is applied.

Perturbations are pure functions ``Mesh -> Mesh`` (or ``-> PointCloud``) with an explicit seed (the
paper's robustness tests, and the change of representation).

``noise`` moves vertices along their normals, ``scale`` multiplies a shape by a factor drawn from a
set, ``downsample`` collapses edges to a fraction of the vertices (pymeshlab), ``sample_points``
turns a mesh into a point cloud. Each is registered by
name; :func:`perturb` applies one by name; :func:`shape_seed` derives a per-shape seed from a run
seed and the shape's name, so that every shape of a dataset gets its own, repeatable draw.
"""

from __future__ import annotations

import hashlib
import inspect
from typing import Any, Literal

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh
from ..registry import Registry

#: the SHREC'10 robustness benchmark's strengths (Bronstein et al. 2010)
STRENGTHS = (1, 2, 3, 4, 5)
#: the declared type of a transformation's ``strength`` (checked by the registry before any work)
Strength = Literal[1, 2, 3, 4, 5]

#: ``func(mesh, *, seed, **params) -> Mesh | PointCloud``; the mesh and the seed are inputs, not parameters
def _takes_a_seed(name: str, func) -> None:
    """A transformation is always called with ``seed=``: one that takes none is refused when it registers,
    not with a bare TypeError when a benchmark first uses it."""
    try:
        params = inspect.signature(func).parameters
    except (TypeError, ValueError):
        return
    if "seed" not in params and not any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        where = f"{getattr(func, '__module__', '?')}.{getattr(func, '__qualname__', func)}"
        raise SpecdescError(f"transformation {name!r} ({where}) takes no seed: every transformation is called as "
                            f"func(mesh, seed=..., **params); add a keyword `seed: int = 0` (unused if it is "
                            f"deterministic)")


PERTURBATIONS = Registry("perturbation", entry_point_group="specdesc.perturbations", inputs=("mesh", "seed"),
                         check=_takes_a_seed)


def register_perturbation(name: str, *, label: str | None = None, strengths: str | None = None, describe=None,
                          tag=None, keep: bool = False, size=None):
    """Decorator: register ``func(mesh, *, seed, **params) -> Mesh`` under ``name``.

    ``label`` is how reports name it; ``strengths`` says what strengths 1..5 mean (for a SHREC'10
    transformation, which takes ``strength``); ``describe(settings) -> str`` says in words what a
    list of settings (parameter dicts) does, for a report's caption; ``tag(params) -> str`` names one
    setting in a table (default: ``"<name> <strength>"``, or the parameters). ``keep`` says that its
    outputs are worth keeping in the mesh cache, because they cost more to redo than to read (remeshing,
    vertex sampling); the others are redone when a shape is read again. ``size(params, n_verts) -> int``
    bounds its output's vertex count for an input of ``n_verts`` (for the cache's disk estimate; default
    ``n_verts``). All are optional.

    A transformation's keyword parameters but ``seed`` are its parameters (checked by name and declared
    type, defaults from the signature); ``mesh`` and ``seed`` are its inputs. In a module of a plugin::

        @register_perturbation("thicken", label="thickening", strengths="0.5%, 1%, 2%, 4%, 8% of the diagonal")
        def thicken(mesh, *, strength: Strength = 3, seed: int = 0) -> Mesh:
            amount = at_strength("thicken", (0.005, 0.01, 0.02, 0.04, 0.08), strength)
            ...

    Parameters
    ----------
    name : str
        The registry name: a non-empty lowercase string not yet taken.
    label : str, optional
        How reports name it; default ``name``.
    strengths : str, optional
        What strengths 1..5 mean, in words.
    describe : callable, optional
        ``describe(settings) -> str``: a list of settings in words (see :func:`describe_settings`).
    tag : callable, optional
        ``tag(params) -> str``: one setting's short label (see :func:`setting_tag`).
    keep : bool, default False
        Keep its outputs in the mesh cache (:class:`~specdesc.datasets.PerturbedDataset`).
    size : callable, optional
        ``size(params, n_verts) -> int``: a bound on its output's vertex count.

    Returns
    -------
    callable
        The decorator; it returns the function unchanged.

    Raises
    ------
    SpecdescError
        When the function is decorated: ``name`` is not lowercase or is taken by another object, or the
        function takes no ``seed`` keyword (nor ``**kwargs``).

    Examples
    --------
    A function without a ``seed`` is refused when it registers, not when a benchmark first calls it:

    >>> def thicken(mesh, *, amount: float = 0.01):
    ...     return mesh
    >>> try:
    ...     register_perturbation("thicken")(thicken)
    ... except SpecdescError as e:
    ...     print(str(e).split(": ")[0])
    transformation 'thicken' (...thicken) takes no seed
    >>> "thicken" in PERTURBATIONS
    False
    """
    meta = {k: v for k, v in (("label", label), ("strengths", strengths), ("describe", describe), ("tag", tag))
            if v is not None}
    meta["keep"] = bool(keep)
    if size is not None:
        meta["size"] = size
    return PERTURBATIONS.register(name, **meta)


def describe_settings(name: str, settings: list[dict]) -> str:
    """A report's words for ``settings`` of transformation ``name``: its own ``describe``, else its
    label and what its strengths mean.

    Parameters
    ----------
    name : str
        A registered transformation.
    settings : list of dict
        The parameter dicts a report's rows use (only a registered ``describe`` reads them).

    Returns
    -------
    str
        A caption fragment.

    Raises
    ------
    SpecdescError
        An unknown transformation.

    Examples
    --------
    >>> describe_settings("noise", [{"level": 0.005}, {"level": 0.01}])
    'noise along normals (rows: levels 0.5%, 1%)'
    >>> describe_settings("holes", [{"strength": 1}, {"strength": 5}])
    'holes (strengths: 1, 2, 4, 6, 8 holes of 1% of the area each)'
    """
    meta = PERTURBATIONS.meta(name)
    if "describe" in meta:
        return meta["describe"](settings)
    return meta["label"] + (f" (strengths: {meta['strengths']})" if meta.get("strengths") else "")


def perturbation_defaults(name: str) -> dict[str, Any]:
    """The parameters of perturbation ``name`` with their defaults.

    Parameters
    ----------
    name : str
        A registered perturbation.

    Returns
    -------
    dict of str to object
        Parameter -> default, in signature order (``mesh`` and ``seed`` are inputs, not parameters).

    Raises
    ------
    SpecdescError
        An unknown perturbation.

    Examples
    --------
    >>> perturbation_defaults("noise")
    {'level': None, 'strength': 4}
    >>> perturbation_defaults("holes")
    {'strength': 3, 'n_holes': None, 'hole_area': 0.01}
    """
    return PERTURBATIONS.parameters(name)


def perturb(mesh: Mesh, name: str, *, seed: int = 0, **params) -> Mesh:
    """Apply the perturbation ``name`` to ``mesh`` with ``seed`` and parameters.

    The parameters are checked first (names and declared types); the same mesh, seed and parameters
    give the same result, and ``mesh`` is not changed.

    Parameters
    ----------
    mesh : Mesh
        The input shape (a PointCloud, for a perturbation that takes one: ``sample_points``).
    name : str
        A registered perturbation (``PERTURBATIONS.names()``).
    seed : int, default 0
        Its random seed (see :func:`shape_seed` for one per shape).
    **params
        Its parameters (:func:`perturbation_defaults`), e.g. ``strength=2`` or ``level=0.01``.

    Returns
    -------
    Mesh or PointCloud
        The perturbed shape (a PointCloud for ``sample_points``).

    Raises
    ------
    SpecdescError
        An unknown perturbation, an unknown parameter or a value of the wrong type (``strength=7``), or
        a perturbation that refuses the shape.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> ball = icosphere(1)
    >>> noisy = perturb(ball, "noise", seed=0, strength=2)
    >>> noisy
    Mesh(n_verts=42, n_faces=80 triangles, name='icosphere1')
    >>> noisy == perturb(ball, "noise", seed=0, strength=2), noisy == perturb(ball, "noise", seed=1, strength=2)
    (True, False)
    >>> perturb(ball, "sample_points", n_points=50)
    PointCloud(n_points=50, with normals, name='icosphere1 (50 uniform samples)')
    >>> try:
    ...     perturb(ball, "noise", strength=7)
    ... except SpecdescError as e:
    ...     print(e)
    perturbation 'noise': strength must be one of 1, 2, 3, 4, 5, got 7
    """
    PERTURBATIONS.resolve(name, params)
    return PERTURBATIONS.get(name)(mesh, seed=seed, **params)


def shape_seed(seed: int, name: str) -> int:
    """A 32-bit seed from a run seed and a shape name (stable across processes and platforms).

    The first four bytes (little-endian) of the SHA-256 of ``"<seed>:<name>"``: unlike ``hash``, the
    same in every process, so that a shape gets the same draw in a worker as in the parent.

    Parameters
    ----------
    seed : int
        The run's seed.
    name : str
        The shape's record name.

    Returns
    -------
    int
        In ``[0, 2**32)``.

    Examples
    --------
    >>> shape_seed(0, "cat0.off"), shape_seed(1, "cat0.off")
    (2454362519, 822253197)
    """
    h = hashlib.sha256(f"{int(seed)}:{name}".encode()).digest()
    return int.from_bytes(h[:4], "little")


def at_strength(name: str, table, strength) -> float:
    """``table[strength - 1]``: the value a transformation's ``strength`` (1..5) stands for.

    Parameters
    ----------
    name : str
        The transformation, for the message.
    table : sequence
        Five values, for strengths 1 to 5.
    strength : int
        1, 2, 3, 4 or 5 (an integer: a bool or a float is refused).

    Returns
    -------
    object
        ``table[strength - 1]``.

    Raises
    ------
    SpecdescError
        A strength that is not an integer from 1 to 5.

    Examples
    --------
    >>> at_strength("noise", (0.001, 0.0025, 0.005, 0.01, 0.02), 3)
    0.005
    >>> try:
    ...     at_strength("noise", (0.001, 0.0025, 0.005, 0.01, 0.02), 3.0)
    ... except SpecdescError as e:
    ...     print(e)
    noise strength must be one of 1, 2, 3, 4, 5, got 3.0
    """
    if isinstance(strength, bool) or not isinstance(strength, (int, np.integer)) or int(strength) not in STRENGTHS:
        raise SpecdescError(f"{name} strength must be one of 1, 2, 3, 4, 5, got {strength!r}")
    return table[int(strength) - 1]


def setting_tag(name: str, params: dict) -> str:
    """A short label for one setting of transformation ``name``: its own ``tag``, else
    ``"<name> <strength>"`` (``holes 3``), else its parameters (``noise level=0.01``).

    Parameters
    ----------
    name : str
        A transformation (one that is not registered gets the default label).
    params : dict
        The setting's parameters, as given (not completed with defaults).

    Returns
    -------
    str
        The label, for a table's row.

    Examples
    --------
    >>> setting_tag("holes", {"strength": 3}), setting_tag("noise", {"level": 0.01})
    ('holes 3', 'noise level=0.01')
    >>> setting_tag("downsample", {"fraction": 0.2})  # its own tag
    'downsample 20%'
    """
    meta = PERTURBATIONS.meta(name) if name in PERTURBATIONS else {}
    if "tag" in meta:
        return meta["tag"](params)
    if set(params) == {"strength"}:
        return f"{name} {params['strength']}"
    return f"{name} " + " ".join(f"{k}={v}" for k, v in params.items())
