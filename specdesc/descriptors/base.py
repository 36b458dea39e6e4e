"""The Descriptor base class and the descriptor registry.

A descriptor is a pure function of a :class:`~specdesc.spectrum.Spectrum` plus its own
parameters. A subclass declares

* its parameters, as annotated class attributes with defaults (``normalize: bool = True``), from
  which the base class makes a keyword-only constructor that stores each verbatim (scikit-learn
  style; a subclass may instead write that ``__init__`` itself). The annotation is the parameter's
  declared type, checked before any work (:func:`specdesc.registry.check_types`): ``bool`` takes
  only true or false, ``Literal["a", "b"]`` only its choices, ``int`` only an integer;
* ``default_operator``, the Laplacian it reads unless told otherwise, and ``needs_vectors``;
* ``compute(spectrum) -> (d,) array``.

The base class owns the parameters every descriptor shares: ``n_eigs`` (the nonzero eigenpairs
read), ``operator`` (any registered operator: the free axis) and ``operator_params`` (checked by
the operator's own signature), and turns them into the :class:`~specdesc.spectrum.SpectrumRequest`
that the eigen-backend serves. Third-party packages register descriptors through the entry-point
group ``specdesc.descriptors``; :func:`specdesc.testing.check_descriptor` checks one.
"""

from __future__ import annotations

import dataclasses
import inspect
import logging
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from ..errors import SpecdescError
from ..operators import OPERATORS, Operator, get_operator
from ..registry import Registry, check_types, parameter_types
from ..spectrum.request import ShapeRequest, SpectrumRequest

DESCRIPTORS = Registry("descriptor", entry_point_group="specdesc.descriptors")
log = logging.getLogger(__name__)


def _a(kind: str) -> str:
    return {"mesh": "a mesh", "pointcloud": "a point cloud"}.get(kind, repr(kind))


def register_descriptor(name: str):
    """Class decorator: register a :class:`Descriptor` subclass under ``name``."""

    def deco(cls):
        if not (isinstance(cls, type) and issubclass(cls, Descriptor)):
            raise SpecdescError(f"{cls!r} registered as descriptor {name!r} is not a Descriptor subclass")
        return DESCRIPTORS.register(name)(cls)

    return deco


class Descriptor:
    """Base class of spectral descriptors.

    Parameters
    ----------
    n_eigs : int
        Nonzero eigenpairs the descriptor reads (after one zero mode per connected component).
    operator : str
        The registered operator whose spectrum is read; default: the class's ``default_operator``.
    operator_params : dict, optional
        That operator's parameters (e.g. ``{"mass": "barycentric"}`` for ``cotangent``); unset
        ones, and ones given as None, take the operator's defaults.

    Attributes
    ----------
    name : str
        Registry key (set by :func:`register_descriptor`).
    label, reference : str
        How reports name it, and its source in short (``DESCRIPTORS.meta(name)``).
    default_operator : str
        The operator a subclass reads by default: ``"cotangent"`` or ``"graph"``.
    needs_vectors : bool
        Whether :meth:`compute` reads eigenvectors.
    needs_area_mass : bool
        Whether :meth:`compute` needs eigenvalues of an operator whose mass measures area
        (Weyl's law); such a descriptor refuses the graph operator.
    rtol : float
        Relative tolerance to which the descriptor is reproducible under rigid motion and vertex
        renumbering (used by the contract check; sampling-based descriptors need more).
    named_settings : dict
        Named parameter sets, e.g. the defaults a tuning replaced (:func:`build_descriptor`'s ``setting``).
    search_space : dict
        The small grid :mod:`specdesc.evaluation.tuning` searches (``experiment=tuning``), overridable
        from the command line (``+task.space.hks.n_eigs=[15,30]``).
    needs_shape : bool
        The descriptor reads the shape itself (:meth:`compute_shape`), not a spectrum of an
        operator: Isomap, whose eigenproblem is a dense MDS of geodesic distances. Its
        :meth:`request` is a ``ShapeRequest`` (its operator spec: the neighbourhood it uses); the pipeline hands it the shape.
    """

    name: ClassVar[str] = ""
    label: ClassVar[str] = ""  # how reports name it (default: the registry name)
    reference: ClassVar[str] = ""  # where it comes from, short (the docstring's References say it whole)
    default_operator: ClassVar[str] = "cotangent"
    needs_vectors: ClassVar[bool] = False
    needs_area_mass: ClassVar[bool] = False
    rtol: ClassVar[float] = 1e-6
    needs_shape: ClassVar[bool] = False
    #: the tuning grid: axis -> values (:mod:`specdesc.evaluation.tuning`). An axis is a parameter, several
    #: joined by ``+`` that move together (values are tuples), ``operator_params.NAME`` or ``distance``
    search_space: ClassVar[dict[str, list]] = {}
    #: named parameter sets (``build_descriptor("shapedna_normalized", setting="paper")``): a default that the evidence
    #: replaced stays reachable under a name
    named_settings: ClassVar[dict[str, dict[str, Any]]] = {}

    # defaults of the shared parameters (a subclass's constructor states its own)
    n_eigs: int = 33
    operator: str = "cotangent"
    operator_params: dict[str, Any] | None = None

    def __init__(self, *, n_eigs: int = 33, operator: str = "cotangent", operator_params: dict | None = None):
        self.n_eigs = n_eigs
        self.operator = operator
        self.operator_params = operator_params

    def __init_subclass__(cls, **kwargs):
        """Make the keyword-only constructor of a subclass from its annotated class attributes.

        Its parameters: ``n_eigs`` (first, unless the subclass places it), the subclass's own, then
        ``operator`` (defaulting to the subclass's ``default_operator``) and ``operator_params``.
        A subclass that writes ``__init__`` itself (or inherits one written so) keeps it.
        """
        super().__init_subclass__(**kwargs)
        if cls.__dict__.get("abstract", False):
            return  # a base for descriptors (PointSignature): its subclasses make their own constructor
        maker = next(k for k in cls.__mro__ if "__init__" in k.__dict__)
        if maker is not Descriptor and "__dataclass_fields__" not in maker.__dict__:
            return  # this class or an ancestor wrote its constructor: it stays
        own = cls.__dict__.get("__annotations__", {})
        ann = {} if "n_eigs" in own else {"n_eigs": "int"}
        ann.update(own)
        if "operator" not in own:
            ann["operator"] = "str"
            cls.operator = cls.default_operator
        ann.setdefault("operator_params", "dict | None")
        cls.__annotations__ = ann
        dataclasses.dataclass(eq=False, repr=False, kw_only=True)(cls)

    # --- parameters (scikit-learn conventions) ---------------------------------------------------
    @classmethod
    def param_names(cls) -> list[str]:
        """Constructor parameters, in the constructor's order."""
        sig = inspect.signature(cls.__init__)
        return [p for p, v in sig.parameters.items() if p != "self" and v.kind in (v.KEYWORD_ONLY, v.POSITIONAL_OR_KEYWORD)]

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        sig = inspect.signature(cls.__init__)
        return {p: sig.parameters[p].default for p in cls.param_names()}

    def get_params(self) -> dict[str, Any]:
        return {p: getattr(self, p) for p in self.param_names()}

    def set_params(self, **params) -> "Descriptor":
        """Set parameters (scikit-learn convention), checked at once."""
        bad = set(params) - set(self.param_names())
        if bad:
            raise SpecdescError(f"{type(self).__name__} has no parameter {', '.join(sorted(bad))}")
        for k, v in params.items():
            setattr(self, k, v)
        self.request()
        return self

    # --- what to compute -------------------------------------------------------------------------
    def check_params(self) -> None:
        """Raise SpecdescError on invalid parameters of the subclass's own (called before any solve)."""

    def n_eigs_required(self) -> int:
        """Nonzero eigenpairs :meth:`compute` reads (``n_eigs`` unless a subclass says otherwise)."""
        return self.n_eigs

    def n_features(self) -> int:
        """Length of the descriptor vector (``n_eigs`` unless a subclass says otherwise)."""
        return int(self.n_eigs)

    def values_are_eigenvalues(self) -> bool:
        """Whether the values are positive eigenvalues (or positive multiples of them), which the
        spectral distances (``wesd``) compare; False unless a subclass says so."""
        return False

    def operator_defaults(self) -> dict[str, Any]:
        """Operator parameters the descriptor sets unless ``operator_params`` does (the diffusion
        map's ``alpha``); none by default."""
        return {}

    def check_operator(self, op: Operator) -> None:
        """Refuse an operator whose spectrum :meth:`compute` cannot read (before any solve)."""
        if self.needs_area_mass and not op.area_mass:
            takers = [n for n in OPERATORS.names() if get_operator(n).area_mass]
            raise SpecdescError(
                f"{self._label()} needs the eigenvalues of an operator whose mass matrix measures area "
                f"(Weyl's law); the {op.name!r} operator's B is the degree matrix. Operators that give one: "
                f"{', '.join(takers)}"
            )

    def __post_init__(self) -> None:
        """A descriptor's parameters are checked when it is built (the request is made then, once)."""
        self.request()

    def request(self) -> "SpectrumRequest | ShapeRequest":
        """What this descriptor reads, made (every parameter checked) once per set of parameters: the
        :class:`~specdesc.spectrum.SpectrumRequest` of its operator spec and eigenpairs, or for a
        descriptor that reads the shape itself (:attr:`needs_shape`) a
        :class:`~specdesc.spectrum.request.ShapeRequest`."""
        key = repr(self.get_params())
        memo = self.__dict__.get("_request")
        if memo is None or memo[0] != key:
            memo = (key, self._make_request())
            self.__dict__["_request"] = memo
        return memo[1]

    def _make_request(self):
        check_types(type(self).__name__, parameter_types(type(self)), self.get_params())
        check_positive_int(self, "n_eigs")
        if not isinstance(self.operator_params, (Mapping, type(None))):
            raise SpecdescError(f"{self._label()}: operator_params must be a mapping, got {self.operator_params!r}")
        self.check_params()
        op = get_operator(self.operator)
        self.check_operator(op)
        n = self.n_eigs_required()
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise SpecdescError(f"{self!r}: needs a positive number of eigenvalues, got {n!r}")
        try:
            params = {**self.operator_defaults(), **{k: v for k, v in (self.operator_params or {}).items()
                                                     if v is not None}}
            req = SpectrumRequest.make(self.operator, params, n_nonzero=int(n),
                                       n_vectors=int(n) if self.needs_vectors else 0)
        except SpecdescError as exc:
            raise SpecdescError(f"{self._label()}: {exc}") from None
        return ShapeRequest(req.spec) if self.needs_shape else req

    def operator_for(self, kind: str, cloud_operator: str | None = None) -> str:
        """The operator this descriptor reads on ``kind`` of shape ("mesh" or "pointcloud"): its
        ``operator`` where that takes the kind, else the one the operator names for it (cotangent,
        which needs faces, names ``robust``, whose point-cloud Laplacian gives the same kind of
        spectrum), or ``cloud_operator`` when given. The one place that rule lives."""
        op = get_operator(self.operator)
        if kind in op.kinds:
            return self.operator
        alt = cloud_operator if kind == "pointcloud" and cloud_operator else op.instead.get(kind)
        if alt is None:
            op.check_kind(kind)  # refuses, naming the operators that take the kind
        return alt

    def for_kind(self, kind: str, cloud_operator: str | None = None) -> "Descriptor":
        """This descriptor, or a copy reading :meth:`operator_for` ``kind`` (its other parameters kept).

        For a configuration that serves meshes and point clouds alike: an ``operator_params`` entry that
        the operator takes on another kind of shape only (a point cloud's ``n_neighbors``, for a mesh) is
        dropped from the copy, with a warning, where :meth:`check_kind` would refuse it."""
        op = self.operator_for(kind, cloud_operator)
        foreign = self._foreign_params(op, kind)
        if op == self.operator and not foreign:
            return self
        params = {**self.get_params(), "operator": op}
        if foreign:
            log.warning("%s on %s: %s not used (%s)", self._label(), _a(kind), ", ".join(foreign),
                        self._foreign_reason(op, kind, foreign))
            params["operator_params"] = {k: v for k, v in self.operator_params.items() if k not in foreign}
        return type(self)(**params)

    def check_kind(self, kind: str) -> None:
        """Refuse ``kind`` of shape ("mesh" or "pointcloud") when the operator does not take it, or when
        ``operator_params`` gives a parameter that the operator's function for that kind does not take
        (``n_neighbors``, the kNN graph's, given for a mesh: it would be ignored).

        Parameters
        ----------
        kind : str
            ``"mesh"`` or ``"pointcloud"``.

        Raises
        ------
        SpecdescError
            The operator does not take that kind, or a parameter would be ignored on it.

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> build_descriptor("lesi", operator_params={"n_neighbors": 6}).check_kind("pointcloud")  # used there
        >>> try:
        ...     build_descriptor("lesi", operator_params={"n_neighbors": 6}).check_kind("mesh")
        ... except SpecdescError as exc:
        ...     print(exc.fault.split("; ")[1])
        n_neighbors is a point cloud's parameter and would be ignored
        """
        op = get_operator(self.operator)
        op.check_kind(kind)
        foreign = self._foreign_params(self.operator, kind)
        if foreign:
            raise SpecdescError(f"{self._label()}: {self._foreign_reason(self.operator, kind, foreign)}; remove "
                                f"{'it' if len(foreign) == 1 else 'them'} from operator_params")

    def _foreign_params(self, operator: str, kind: str) -> list[str]:
        """The given (not None) ``operator_params`` that ``operator``'s function for ``kind`` does not take."""
        op = get_operator(operator)
        if kind not in op.funcs:
            return []
        own = op.parameters(kind)
        return sorted(k for k, v in (self.operator_params or {}).items() if v is not None and k not in own)

    @staticmethod
    def _foreign_reason(operator: str, kind: str, foreign: list[str]) -> str:
        op = get_operator(operator)
        own = ", ".join(op.parameters(kind)) or "no parameters"
        others = [_a(k) for k in op.kinds if k != kind and set(foreign) & set(op.parameters(k))]
        whose = f"{' or '.join(others)}'s" if others else "no kind of shape's"
        verb = "is" if len(foreign) == 1 else "are"
        return (f"operator {operator!r} on {_a(kind)} takes {own}; {', '.join(foreign)} {verb} {whose} "
                f"parameter{'s' if len(foreign) > 1 else ''} and would be ignored")

    @classmethod
    def operators(cls) -> list[str]:
        """The registered operators that the descriptor, with its default parameters, can read."""
        ok = []
        for name in OPERATORS.names():
            try:
                cls(operator=name).request()
            except SpecdescError:
                continue
            ok.append(name)
        return ok

    def compute(self, spectrum) -> np.ndarray:
        """The descriptor of one spectrum: a (d,) float64 array."""
        raise NotImplementedError

    def compute_shape(self, shape) -> np.ndarray:
        """The descriptor of one shape (:attr:`needs_shape` descriptors): a (d,) float64 array."""
        raise NotImplementedError

    def __call__(self, spectrum) -> np.ndarray:
        """The descriptor of a spectrum (of a shape, for a :attr:`needs_shape` descriptor)."""
        if self.needs_shape:
            if getattr(spectrum, "kind", None) not in ("mesh", "pointcloud"):
                raise SpecdescError(f"{self._label()} reads a shape (a Mesh or PointCloud), not a "
                                    f"{type(spectrum).__name__}")
            return np.asarray(self.compute_shape(spectrum), dtype=np.float64)
        req = self.request()
        if not req.matches(spectrum):
            raise SpecdescError(f"{self._label()} reads the {req} spectrum, got a {spectrum.operator!r} one "
                                f"with {spectrum.params}", spectrum.source)
        return np.asarray(self.compute(spectrum), dtype=np.float64)

    def _label(self) -> str:
        return f"{self.name or type(self).__name__} on {self.operator!r}"

    def __repr__(self) -> str:
        ps = ", ".join(f"{k}={v!r}" for k, v in self.get_params().items())
        return f"{type(self).__name__}({ps})"

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and self.get_params() == other.get_params()

    def __hash__(self) -> int:
        return hash((type(self).__name__, tuple(sorted((k, repr(v)) for k, v in self.get_params().items()))))


def setting_params(name: str, setting: str) -> dict[str, Any]:
    """The parameters of the named setting ``setting`` of the registered descriptor ``name``."""
    cls = DESCRIPTORS.get(name)
    known = dict(cls.named_settings)
    if setting not in known:
        raise SpecdescError(f"{name} has no setting {setting!r}; its named settings: "
                            f"{', '.join(sorted(known)) or 'none'}")
    return dict(known[setting])


def build_descriptor(descriptor: "str | Descriptor", *, setting: str | None = None, **params: Any) -> Descriptor:
    """A Descriptor instance from a registry name (plus parameters, checked) or an instance.

    ``setting`` names one of the descriptor's ``named_settings`` (the parameters a tuning replaced, a
    paper's): its parameters, then ``params`` over them."""
    if isinstance(descriptor, Descriptor):
        if params or setting:
            raise SpecdescError("pass parameters either to the descriptor instance or by name, not both")
        return descriptor
    if setting is not None:
        params = {**setting_params(descriptor, setting), **params}
    return DESCRIPTORS.build(descriptor, **params)


def descriptor_labels(descriptors) -> list[tuple[str, Descriptor]]:
    """(label, Descriptor) pairs from a name, an instance, a list of them or a mapping label -> one.

    Labels default to the registry names; a repeated name gets ``#2``, ``#3``...
    """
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


def check_positive_int(owner: Descriptor, name: str, minimum: int = 1) -> int:
    v = getattr(owner, name)
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < minimum:
        raise SpecdescError(f"{type(owner).__name__}: {name} must be an integer >= {minimum}, got {v!r}")
    return int(v)
