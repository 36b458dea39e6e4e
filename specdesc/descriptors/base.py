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
    """Class decorator: register a :class:`Descriptor` subclass under ``name``.

    The class gets ``name`` as its class attribute ``name`` and becomes what
    :func:`build_descriptor` (and every configuration) builds from that name.

    Parameters
    ----------
    name : str
        The registry key: a non-empty lowercase string not registered yet.

    Returns
    -------
    callable
        The decorator: it registers the class it is given and returns that class unchanged (but for
        its ``name``).

    Raises
    ------
    SpecdescError
        When the decorator is applied: to something that is not a :class:`Descriptor` subclass, or with
        a name that is not lowercase or is already taken by another class.

    Examples
    --------
    The built-ins register themselves so (``@register_descriptor("lesi")`` above ``class LESI``):

    >>> from specdesc.descriptors import DESCRIPTORS, LESI
    >>> DESCRIPTORS.get("lesi") is LESI, LESI.name
    (True, 'lesi')

    Only a Descriptor subclass is taken:

    >>> try:
    ...     register_descriptor("not_one")(int)
    ... except SpecdescError as exc:
    ...     print(exc)
    <class 'int'> registered as descriptor 'not_one' is not a Descriptor subclass
    """

    def deco(cls):
        if not (isinstance(cls, type) and issubclass(cls, Descriptor)):
            raise SpecdescError(f"{cls!r} registered as descriptor {name!r} is not a Descriptor subclass")
        return DESCRIPTORS.register(name)(cls)

    return deco


class Descriptor:
    """Base class of spectral descriptors.

    Parameters
    ----------
    n_eigs : int, default 33
        Nonzero eigenpairs the descriptor reads (after one zero mode per connected component); each
        subclass states its own default.
    operator : str, default "cotangent"
        The registered operator whose spectrum is read; in a subclass the default is the class's
        ``default_operator``.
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

    Raises
    ------
    SpecdescError
        From a subclass's generated constructor, for a parameter of the wrong type or value, or an
        operator the descriptor cannot read (:meth:`request` is made when the descriptor is built).

    Examples
    --------
    A subclass declares its parameters as annotated class attributes and implements :meth:`compute`;
    the constructor is made from them:

    >>> from specdesc import compute_spectrum
    >>> from specdesc.mesh.shapes import icosphere
    >>> class FirstEigenvalues(Descriptor):
    ...     n_eigs: int = 5
    ...     def compute(self, spectrum):
    ...         return spectrum.nonzero(self.n_eigs)
    >>> d = FirstEigenvalues()
    >>> d
    FirstEigenvalues(n_eigs=5, operator='cotangent', operator_params=None)
    >>> print(d.request())
    cotangent(mass='voronoi'): 5 eigenvalues
    >>> s = compute_spectrum(icosphere(2), d.request().spec, n_nonzero=5, cache=False)
    >>> d(s).round(4).tolist()  # the sphere's first eigenvalue, l(l + 1) = 2, is threefold
    [2.0, 2.0, 2.0, 5.8653, 5.8653]

    Its parameters are checked when it is built:

    >>> try:
    ...     FirstEigenvalues(n_eigs=0)
    ... except SpecdescError as exc:
    ...     print(exc)
    FirstEigenvalues: n_eigs must be an integer >= 1, got 0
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
        """Constructor parameters, in the constructor's order.

        Returns
        -------
        list of str
            The names of the keyword (and positional-or-keyword) parameters of ``cls.__init__``,
            ``self`` left out.

        Examples
        --------
        >>> from specdesc.descriptors import ShapeDNA
        >>> ShapeDNA.param_names()
        ['n_eigs', 'normalize', 'operator', 'operator_params']
        """
        sig = inspect.signature(cls.__init__)
        return [p for p, v in sig.parameters.items() if p != "self" and v.kind in (v.KEYWORD_ONLY, v.POSITIONAL_OR_KEYWORD)]

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        """The constructor's default of every parameter.

        Returns
        -------
        dict
            Parameter name -> its default in the signature of ``cls.__init__``, in the order of
            :meth:`param_names`.

        Examples
        --------
        >>> from specdesc.descriptors import LESI
        >>> LESI.defaults()
        {'n_eigs': 33, 'normalize': True, 'operator': 'graph', 'operator_params': None}
        """
        sig = inspect.signature(cls.__init__)
        return {p: sig.parameters[p].default for p in cls.param_names()}

    def get_params(self) -> dict[str, Any]:
        """The current value of every parameter (scikit-learn convention).

        Returns
        -------
        dict
            Parameter name -> the value this instance holds, in the order of :meth:`param_names`.

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> build_descriptor("lesi", n_eigs=10).get_params()
        {'n_eigs': 10, 'normalize': True, 'operator': 'graph', 'operator_params': None}
        """
        return {p: getattr(self, p) for p in self.param_names()}

    def set_params(self, **params) -> "Descriptor":
        """Set parameters (scikit-learn convention), checked at once.

        The values are set, then the request is made again (:meth:`request`), which checks every
        parameter.

        Parameters
        ----------
        **params
            New values of some of the parameters of :meth:`param_names`.

        Returns
        -------
        Descriptor
            This instance, changed in place.

        Raises
        ------
        SpecdescError
            For a name that is not a parameter (nothing is set then), or a value that the check
            refuses (the values were set already and stay set).

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> d = build_descriptor("hks", n_eigs=10)
        >>> d.set_params(n_times=4) is d, d.n_features()  # 4 times, 5 quantiles each
        (True, 20)
        >>> try:
        ...     d.set_params(n_time=4)
        ... except SpecdescError as exc:
        ...     print(exc)
        HKS has no parameter n_time
        """
        bad = set(params) - set(self.param_names())
        if bad:
            raise SpecdescError(f"{type(self).__name__} has no parameter {', '.join(sorted(bad))}")
        for k, v in params.items():
            setattr(self, k, v)
        self.request()
        return self

    # --- what to compute -------------------------------------------------------------------------
    def check_params(self) -> None:
        """Raise SpecdescError on invalid parameters of the subclass's own (called before any solve).

        :meth:`request` calls it after the shared checks (declared types, ``n_eigs``,
        ``operator_params``), so a descriptor is checked when it is built and when its parameters
        change; the base class checks nothing more.

        Raises
        ------
        SpecdescError
            In a subclass, for a parameter value that the declared type lets through but the
            descriptor cannot use (a grid in the wrong order, more coefficients than there are).

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> build_descriptor("lesi").check_params()  # nothing to refuse
        >>> try:
        ...     build_descriptor("cshapedna", n_eigs=10, n_coeffs=7)  # built: checked
        ... except SpecdescError as exc:
        ...     print(exc)
        CShapeDNA: n_coeffs=7 exceeds the 6 distinct DFT coefficients of 10 eigenvalues
        """

    def n_eigs_required(self) -> int:
        """Nonzero eigenpairs :meth:`compute` reads (``n_eigs`` unless a subclass says otherwise).

        Returns
        -------
        int
            The ``n_nonzero`` of the :meth:`request` (and its ``n_vectors`` where :attr:`needs_vectors`).

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> build_descriptor("cshapedna").n_eigs_required()
        66
        """
        return self.n_eigs

    def n_features(self) -> int:
        """Length of the descriptor vector (``n_eigs`` unless a subclass says otherwise).

        Returns
        -------
        int
            ``d``, the length of what :meth:`compute` returns.

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> build_descriptor("shapedna", n_eigs=20).n_features()
        20
        >>> build_descriptor("gps").n_features()  # 4 shells: 10 pairs of them, 16 bins each
        160
        """
        return int(self.n_eigs)

    def values_are_eigenvalues(self) -> bool:
        """Whether the values are positive eigenvalues (or positive multiples of them), which the
        spectral distances (``wesd``) compare; False unless a subclass says so.

        Returns
        -------
        bool
            True where the descriptor's values are eigenvalues, or positive multiples of them.

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> build_descriptor("lesi").values_are_eigenvalues()  # log-normalized: not eigenvalues
        False
        >>> build_descriptor("lesi", normalize=False).values_are_eigenvalues()
        True
        """
        return False

    def operator_defaults(self) -> dict[str, Any]:
        """Operator parameters the descriptor sets unless ``operator_params`` does (the diffusion
        map's ``alpha``); none by default.

        Returns
        -------
        dict
            Operator parameter -> value, under the given (not None) ``operator_params`` in the
            :meth:`request`.

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> build_descriptor("lesi").operator_defaults()
        {}
        >>> build_descriptor("diffusion_map").operator_defaults()
        {'alpha': 1.0, 't_rule': 'dmax'}
        """
        return {}

    def check_operator(self, op: Operator) -> None:
        """Refuse an operator whose spectrum :meth:`compute` cannot read (before any solve).

        The base class refuses, for a descriptor that :attr:`needs_area_mass`, an operator whose
        mass does not measure area (``graph``, ``lle``); a subclass may refuse more.

        Parameters
        ----------
        op : Operator
            The registered operator (``specdesc.operators.get_operator(name)``).

        Raises
        ------
        SpecdescError
            The descriptor cannot read that operator's spectrum; the message names the operators
            that would do.

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> from specdesc.operators import get_operator
        >>> d = build_descriptor("shapedna", normalize="area")
        >>> d.check_operator(get_operator("robust"))  # its mass measures area
        >>> try:
        ...     d.check_operator(get_operator("graph"))
        ... except SpecdescError as exc:
        ...     print(str(exc).split("; ")[0])
        shapedna on 'cotangent' needs the eigenvalues of an operator whose mass matrix measures area (Weyl's law)
        """
        if op.dim == 3 and self.needs_vectors:
            takers = sorted(n for n in DESCRIPTORS.names() if not getattr(DESCRIPTORS.get(n), "needs_vectors", False))
            raise SpecdescError(
                f"{self._label()} reads eigenvectors on the surface, and the {op.name!r} operator's live on the "
                f"solid's vertices (its interior too); descriptors that read its eigenvalues: {', '.join(takers)}")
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
        :class:`~specdesc.spectrum.request.ShapeRequest`.

        The checks, in order: the declared types of the parameters, ``n_eigs`` (an integer >= 1),
        ``operator_params`` (a mapping or None), :meth:`check_params`, the operator (registered, then
        :meth:`check_operator`) and its parameters: :meth:`operator_defaults` under the given
        ``operator_params``, None values left out. The request is remembered until a parameter changes.

        Returns
        -------
        SpectrumRequest or ShapeRequest
            The operator spec (parameters resolved, defaults filled in), :meth:`n_eigs_required`
            nonzero eigenvalues and as many eigenvectors where :attr:`needs_vectors`; for a
            :attr:`needs_shape` descriptor, the operator spec alone.

        Raises
        ------
        SpecdescError
            A parameter of the wrong type or value, an unknown operator, one the descriptor cannot read,
            or an operator parameter that the operator does not take.

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> print(build_descriptor("hks").request())
        cotangent(mass='voronoi'): 15 eigenvalues, 15 eigenvectors
        >>> print(build_descriptor("lesi", n_eigs=20).request())
        graph(alpha=0.0, n_neighbors=10, t=None, t_rule='dmax'): 20 eigenvalues
        >>> type(build_descriptor("isomap").request()).__name__
        'ShapeRequest'
        """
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
        spectrum), or ``cloud_operator`` when given. The one place that rule lives.

        Parameters
        ----------
        kind : {"mesh", "pointcloud"}
            The kind of shape to be described.
        cloud_operator : str, optional
            The operator to read on a point cloud when the descriptor's own does not take point clouds
            (it overrides the one the operator names; it is not checked here). Ignored for a mesh, and
            when the descriptor's operator takes point clouds.

        Returns
        -------
        str
            A registered operator's name.

        Raises
        ------
        SpecdescError
            The descriptor's operator does not take ``kind`` and names no replacement for it (nor is
            ``cloud_operator`` given for a point cloud).

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> d = build_descriptor("shapedna")  # on cotangent, which needs faces
        >>> d.operator_for("mesh"), d.operator_for("pointcloud"), d.operator_for("pointcloud", "graph")
        ('cotangent', 'robust', 'graph')
        >>> build_descriptor("lesi").operator_for("pointcloud", "robust")  # graph takes point clouds
        'graph'
        """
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
        dropped from the copy, with a warning, where :meth:`check_kind` would refuse it.

        Parameters
        ----------
        kind : {"mesh", "pointcloud"}
            The kind of shape to be described.
        cloud_operator : str, optional
            As for :meth:`operator_for`: the operator to read on a point cloud when the descriptor's own
            does not take one.

        Returns
        -------
        Descriptor
            This very instance when its operator takes ``kind`` and no parameter has to be dropped;
            otherwise a new instance of the same class (its parameters checked).

        Raises
        ------
        SpecdescError
            As :meth:`operator_for`, or when the copy's parameters do not suit the new operator.

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> d = build_descriptor("shapedna", n_eigs=20)
        >>> d.for_kind("mesh") is d
        True
        >>> d.for_kind("pointcloud")
        ShapeDNA(n_eigs=20, normalize='reweight', operator='robust', operator_params=None)
        """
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
        """The registered operators that the descriptor, with its default parameters, can read.

        Each registered operator is tried as ``cls(operator=name)``: those whose :meth:`request` is
        made without a :class:`~specdesc.SpecdescError` are kept.

        Returns
        -------
        list of str
            Operator names, sorted.

        Examples
        --------
        >>> from specdesc.descriptors import CShapeDNA, Isomap, LESI
        >>> LESI.operators()
        ['cotangent', 'graph', 'lle', 'robust', 'volume']
        >>> CShapeDNA.operators()  # needs an operator whose mass measures area (or a solid's volume)
        ['cotangent', 'robust', 'volume']
        >>> Isomap.operators()
        ['graph']
        >>> from specdesc.descriptors import HKS
        >>> "volume" in HKS.operators()  # reads eigenvectors on the surface
        False
        """
        ok = []
        for name in OPERATORS.names():
            try:
                cls(operator=name).request()
            except SpecdescError:
                continue
            ok.append(name)
        return ok

    def compute(self, spectrum) -> np.ndarray:
        """The descriptor of one spectrum: a (d,) float64 array.

        A subclass implements it (the base class raises NotImplementedError). It does not check that
        the spectrum is the one :meth:`request` asks for: calling the descriptor itself does that.

        Parameters
        ----------
        spectrum : Spectrum
            A spectrum of the operator of :meth:`request`, holding at least :meth:`n_eigs_required`
            nonzero eigenvalues (and their eigenvectors where :attr:`needs_vectors`).

        Returns
        -------
        (d,) float64 array
            ``d`` is :meth:`n_features`.

        Raises
        ------
        NotImplementedError
            In the base class.

        Examples
        --------
        >>> from specdesc import build_descriptor, compute_spectrum
        >>> from specdesc.mesh.shapes import icosphere
        >>> d = build_descriptor("shapedna", n_eigs=5, normalize="none")
        >>> s = compute_spectrum(icosphere(2), d.request().spec, n_nonzero=5, cache=False)
        >>> d.compute(s).round(4).tolist()
        [2.0, 2.0, 2.0, 5.8653, 5.8653]
        """
        raise NotImplementedError

    def compute_shape(self, shape) -> np.ndarray:
        """The descriptor of one shape (:attr:`needs_shape` descriptors): a (d,) float64 array.

        A subclass that reads the shape itself implements it instead of :meth:`compute` (the base class
        raises NotImplementedError).

        Parameters
        ----------
        shape : Mesh or PointCloud
            The shape, as given (the descriptor cleans it as it needs).

        Returns
        -------
        (d,) float64 array
            ``d`` is :meth:`n_features`.

        Raises
        ------
        NotImplementedError
            In the base class.

        Examples
        --------
        >>> from specdesc import build_descriptor
        >>> from specdesc.mesh.shapes import blob
        >>> x = build_descriptor("isomap", n_eigs=4, n_landmarks=20).compute_shape(blob(2))
        >>> x.shape, float(x[0])
        ((4,), 1.0)
        """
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
    """The parameters of the named setting ``setting`` of the registered descriptor ``name``.

    Parameters
    ----------
    name : str
        A registered descriptor.
    setting : str
        One of its ``named_settings``.

    Returns
    -------
    dict
        Parameter -> value (a copy: changing it does not change the setting).

    Raises
    ------
    SpecdescError
        An unknown descriptor, or a setting it does not have (the message lists those it has).

    Examples
    --------
    >>> setting_params("wks", "hand_set")
    {'sigma': 0.4}
    >>> try:
    ...     setting_params("wks", "paper")
    ... except SpecdescError as exc:
    ...     print(exc)
    wks has no setting 'paper'; its named settings: hand_set
    """
    cls = DESCRIPTORS.get(name)
    known = dict(cls.named_settings)
    if setting not in known:
        raise SpecdescError(f"{name} has no setting {setting!r}; its named settings: "
                            f"{', '.join(sorted(known)) or 'none'}")
    return dict(known[setting])


def build_descriptor(descriptor: "str | Descriptor", *, setting: str | None = None, **params: Any) -> Descriptor:
    """A Descriptor instance from a registry name (plus parameters, checked) or an instance.

    ``setting`` names one of the descriptor's ``named_settings`` (the parameters a tuning replaced, a
    paper's): its parameters, then ``params`` over them.

    Parameters
    ----------
    descriptor : str or Descriptor
        A registry name (``DESCRIPTORS.names()``), or an instance, which is returned as it is.
    setting : str, optional
        A named setting of the descriptor (:func:`setting_params`); only with a name.
    **params
        The descriptor's parameters (checked against its constructor's names and declared types);
        only with a name.

    Returns
    -------
    Descriptor
        A new instance built from the name, or ``descriptor`` itself when it is an instance.

    Raises
    ------
    SpecdescError
        An unknown name, setting or parameter, a value its check refuses, or an instance given with
        ``setting`` or parameters.

    Examples
    --------
    >>> build_descriptor("wks", setting="hand_set", n_eigs=50)
    WKS(n_eigs=50, n_energies=8, e_min=1.5, e_max=7.0, sigma=0.4, quantiles=(0.1, 0.25, 0.5, 0.75, 0.9), log=False,
        operator='cotangent', operator_params=None)
    >>> d = build_descriptor("lesi")
    >>> build_descriptor(d) is d
    True
    >>> try:
    ...     build_descriptor("wks", sigmaa=0.4)
    ... except SpecdescError as exc:
    ...     print(str(exc).split(";")[0], "...", str(exc).split(". ")[-1])
    descriptor 'wks' has no parameter sigmaa ... Did you mean 'sigma'?
    """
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

    Parameters
    ----------
    descriptors : str, Descriptor, iterable of them, or mapping
        One descriptor (a registry name or an instance), several, or a mapping label -> name or
        instance (its labels kept, in its order). Each is built by :func:`build_descriptor`, with its
        default parameters for a name.

    Returns
    -------
    list of (str, Descriptor)
        The pairs, in the order given.

    Raises
    ------
    SpecdescError
        An unknown descriptor name.

    Examples
    --------
    >>> [label for label, _ in descriptor_labels(["hks", "hks", "wks"])]
    ['hks', 'hks#2', 'wks']
    >>> descriptor_labels({"raw": build_descriptor("lesi", normalize=False)})
    [('raw', LESI(n_eigs=33, normalize=False, operator='graph', operator_params=None))]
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
