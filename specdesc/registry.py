"""A small name -> object registry with entry-point plugins and one parameter check.

Built-in descriptors, operators, datasets and perturbations register themselves with a decorator;
third-party packages add theirs through the entry-point group given to the registry (for
descriptors: ``specdesc.descriptors``), loaded lazily the first time a name is looked up or listed.

A registered object's parameters are the keyword parameters of its signature (a class's
constructor, a function's keyword arguments), less the ``inputs`` the caller passes itself (an
operator's mesh, a perturbation's mesh and seed). :meth:`Registry.resolve` and
:meth:`Registry.build` check keyword arguments against them, so that every kind of plugin refuses
an unknown parameter with the same message, listing the known ones with their defaults. The same
check holds every value to the type its signature declares (:func:`check_types`): a ``bool``
parameter takes only true or false, a ``Literal["a", "b"]`` one only its choices, an ``int`` one
only an integer, so that ``normalize="no"`` is refused rather than read by its truthiness. A
number's range is declared with :class:`Range` in ``typing.Annotated`` (``t: Annotated[float,
Range(0, open_low=True)] | None``), so that ``t=-1`` is refused before any shape is read.
"""

from __future__ import annotations

import difflib
import inspect
import logging
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import Annotated, Any, Callable, Iterator, Literal, Union

from .errors import SpecdescError

log = logging.getLogger(__name__)

#: marks a parameter without a default in :meth:`Registry.parameters`
REQUIRED = inspect.Parameter.empty


class Registry:
    """Maps lowercase names to objects (classes or functions).

    Parameters
    ----------
    kind : str
        What the registry holds ("descriptor", "operator", ...), used in messages.
    entry_point_group : str, optional
        Entry-point group scanned once, lazily, for third-party objects.
    inputs : tuple of str, default ()
        Argument names that are inputs passed by the caller, not parameters (``("mesh",)``).
    check : callable, optional
        ``check(name, obj)``, called by :meth:`add` before an object is registered; it raises
        :class:`~specdesc.SpecdescError` for an object this registry cannot hold (a transformation
        without a ``seed`` parameter, say).

    See Also
    --------
    specdesc.DESCRIPTORS, specdesc.OPERATORS : The registries of the built-in plugins.

    Examples
    --------
    >>> from typing import Literal
    >>> from specdesc import SpecdescError
    >>> from specdesc.registry import Registry
    >>> widgets = Registry("widget")
    >>> @widgets.register("box", label="Box")
    ... def box(size: int = 1, style: Literal["plain", "fancy"] = "plain"):
    ...     return f"{style} box of size {size}"
    >>> widgets.names(), "box" in widgets, widgets.label("box")
    (['box'], True, 'Box')
    >>> widgets.build("box", size=3)
    'plain box of size 3'
    >>> try:
    ...     widgets.build("box", style="round")
    ... except SpecdescError as e:
    ...     print(e)
    widget 'box': style must be one of 'plain', 'fancy', got 'round'
    """

    def __init__(self, kind: str, entry_point_group: str | None = None, *, inputs: tuple[str, ...] = (),
                 check: Callable[[str, Any], None] | None = None):
        self.kind = kind
        self.entry_point_group = entry_point_group
        self.inputs = tuple(inputs)
        self._check = check  # raises SpecdescError for an object this registry cannot hold
        self._items: dict[str, Any] = {}
        self._meta: dict[str, dict[str, Any]] = {}
        self._plugins_loaded = entry_point_group is None

    def register(self, name: str, **meta: Any) -> Callable[[Any], Any]:
        """Decorator registering ``obj`` under ``name``; a duplicate name is an error.

        A registered class gets its registry key as the class attribute ``name``. ``meta`` is what the
        plugin says of itself for reports and listings (``label``, ``reference``, a transformation's
        ``strengths`` and ``describe``): see :meth:`meta`.

        Parameters
        ----------
        name : str
            The key: a non-empty lowercase string.
        **meta
            Stored for :meth:`meta`, over what the object says of itself.

        Returns
        -------
        callable
            The decorator: it registers its argument with :meth:`add` and returns it unchanged
            (but for a class's ``name``).

        Raises
        ------
        SpecdescError
            When the decorated object is registered: ``name`` is not a lowercase string, is taken by
            another object, or the registry's ``check`` refuses the object.

        Examples
        --------
        >>> from specdesc.registry import Registry
        >>> widgets = Registry("widget")
        >>> @widgets.register("cone", reference="Apollonius")
        ... class Cone:
        ...     def __init__(self, height: float = 1.0):
        ...         self.height = height
        >>> Cone.name, widgets.get("cone") is Cone, widgets.meta("cone")["reference"]
        ('cone', True, 'Apollonius')
        """

        def deco(obj: Any) -> Any:
            self.add(name, obj, **meta)
            if isinstance(obj, type):
                obj.name = name
            return obj

        return deco

    def add(self, name: str, obj: Any, **meta: Any) -> None:
        """Register ``obj`` under ``name`` (lowercase); raises on a duplicate.

        Registering the same object under the same name again does nothing (but add ``meta``).
        Unlike :meth:`register`, this does not set a class's ``name`` attribute.

        Parameters
        ----------
        name : str
            The key: a non-empty lowercase string.
        obj : object
            The class or function to register.
        **meta
            Stored for :meth:`meta` (``label``, ``reference``, ...).

        Raises
        ------
        SpecdescError
            When ``name`` is not a non-empty lowercase string, another object holds it already, or
            the registry's ``check`` refuses ``obj``.

        Examples
        --------
        >>> from specdesc import SpecdescError
        >>> from specdesc.registry import Registry
        >>> widgets = Registry("widget")
        >>> widgets.add("twice", lambda x=1: 2 * x, label="Twice")
        >>> widgets.build("twice", x=4), widgets.label("twice")
        (8, 'Twice')
        >>> try:
        ...     widgets.add("twice", lambda x=1: 3 * x)
        ... except SpecdescError as e:
        ...     print(str(e)[:44])
        a widget named 'twice' is already registered
        """
        if not isinstance(name, str) or not name or name != name.lower():
            raise SpecdescError(f"{self.kind} names must be non-empty lowercase strings, got {name!r}")
        if name in self._items and self._items[name] is not obj:
            raise SpecdescError(f"a {self.kind} named {name!r} is already registered ({self._items[name]!r})")
        if self._check is not None:
            self._check(name, obj)
        self._items[name] = obj
        if meta:
            self._meta.setdefault(name, {}).update(meta)

    def meta(self, name: str) -> dict[str, Any]:
        """What ``name`` says of itself: ``label`` (for tables; default the name), ``reference``,
        ``summary`` (its docstring's first paragraph on one line), and whatever it registered with
        (a class's ``label`` and ``reference`` attributes count too).

        Parameters
        ----------
        name : str
            A registered name.

        Returns
        -------
        dict
            ``label``, ``reference`` (default ``""``), ``summary`` (``""`` without a docstring), and
            every key the object was registered with, which wins over the class attributes.

        Raises
        ------
        SpecdescError
            An unknown name (as :meth:`get`).

        Examples
        --------
        >>> from specdesc.registry import Registry
        >>> widgets = Registry("widget")
        >>> def box(size: int = 1):
        ...     '''A box of the given size.
        ...
        ...     More about boxes.'''
        >>> widgets.add("box", box, label="Box")
        >>> widgets.meta("box")
        {'label': 'Box', 'reference': '', 'summary': 'A box of the given size.'}
        """
        obj = self.get(name)
        doc = " ".join((inspect.getdoc(obj) or "").split("\n\n")[0].split())
        out = {"label": name, "reference": "", "summary": doc}
        for key in ("label", "reference"):
            v = getattr(obj, key, None) if isinstance(obj, type) else None
            if isinstance(v, str) and v:
                out[key] = v
        out.update(self._meta.get(name, {}))
        return out

    def label(self, name: str) -> str:
        """The name a report prints for ``name`` (its ``label``; the name itself when it has none);
        a name that is not registered is its own label.

        Parameters
        ----------
        name : str
            A name, registered or not.

        Returns
        -------
        str
            The label of :meth:`meta`, or ``str(name)`` for an unknown name.

        Examples
        --------
        >>> from specdesc.registry import Registry
        >>> widgets = Registry("widget")
        >>> widgets.add("box", lambda size=1: size, label="Box")
        >>> widgets.add("cone", lambda height=1: height)
        >>> widgets.label("box"), widgets.label("cone"), widgets.label("sphere")
        ('Box', 'cone', 'sphere')
        """
        return self.meta(name)["label"] if name in self else str(name)

    def _load_plugins(self) -> None:
        if self._plugins_loaded:
            return
        self._plugins_loaded = True
        for ep in entry_points(group=self.entry_point_group):
            if ep.name in self._items:
                raise SpecdescError(
                    f"entry point {ep.value!r} registers a {self.kind} named {ep.name!r}, "
                    f"which is already registered"
                )
            try:
                obj = ep.load()
            except Exception as exc:  # a broken plugin must not break the built-ins
                log.warning("could not load %s plugin %r (%s): %s", self.kind, ep.name, ep.value, exc)
                continue
            if ep.name in self._items:  # its module registered it when imported (a register_* decorator)
                continue
            self.add(ep.name, obj)
            if isinstance(obj, type):
                obj.name = ep.name

    def get(self, name: str) -> Any:
        """The object registered as ``name``; an unknown name lists the known ones.

        Loads the entry-point plugins first, the first time any name is looked up.

        Parameters
        ----------
        name : str
            A registered name.

        Returns
        -------
        object
            The registered class or function itself (not an instance: see :meth:`build`).

        Raises
        ------
        SpecdescError
            An unknown name; the message lists the known names and suggests the closest one.

        Examples
        --------
        >>> from specdesc import SpecdescError
        >>> from specdesc.registry import Registry
        >>> widgets = Registry("widget")
        >>> widgets.add("box", dict)
        >>> widgets.get("box") is dict
        True
        >>> try:
        ...     widgets.get("bxo")
        ... except SpecdescError as e:
        ...     print(e)
        unknown widget 'bxo'; known: box. Did you mean 'box'?...
        """
        self._load_plugins()
        try:
            return self._items[name]
        except (KeyError, TypeError):
            known = sorted(self._items)
            close = difflib.get_close_matches(str(name), known, n=1)
            hint = f" Did you mean {close[0]!r}?" if close else ""
            from ._plugins import loaded_plugins

            loaded = loaded_plugins()
            if loaded:
                hint += (f" (plugin modules imported in this process: {', '.join(loaded)}; none of them "
                         f"registers the {self.kind} {name!r})")
            raise SpecdescError(f"unknown {self.kind} {name!r}; known: {', '.join(known)}.{hint}") from None

    def names(self) -> list[str]:
        """Every registered name, sorted (the entry-point plugins loaded first).

        Returns
        -------
        list of str
            The names, in alphabetical order.

        Examples
        --------
        >>> from specdesc.registry import Registry
        >>> widgets = Registry("widget")
        >>> widgets.add("cone", tuple)
        >>> widgets.add("box", list)
        >>> widgets.names()
        ['box', 'cone']
        """
        self._load_plugins()
        return sorted(self._items)

    # --- parameters: one check for every kind of plugin ------------------------------------------
    def parameters(self, name: str) -> dict[str, Any]:
        """``{parameter: default}`` of ``name``'s signature (:data:`REQUIRED` where there is none).

        An object wrapping a function (``__wrapped__``, as :func:`functools.wraps` sets) is read
        through to the function. Only named parameters count (keyword-only and positional-or-keyword,
        not ``*args`` or ``**kwargs``), less the registry's ``inputs``.

        Parameters
        ----------
        name : str
            A registered name.

        Returns
        -------
        dict
            ``{parameter: default}`` in signature order, :data:`REQUIRED` as the default of a
            parameter without one.

        Raises
        ------
        SpecdescError
            An unknown name (as :meth:`get`).

        Examples
        --------
        >>> from specdesc.registry import REQUIRED, Registry
        >>> operators = Registry("operator", inputs=("mesh",))
        >>> operators.add("scaled", lambda mesh, factor, *, shift=0.0: None)
        >>> params = operators.parameters("scaled")
        >>> params, params["factor"] is REQUIRED
        ({'factor': <class 'inspect._empty'>, 'shift': 0.0}, True)
        """
        sig = inspect.signature(self.get(name))
        kinds = (inspect.Parameter.KEYWORD_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
        return {p.name: p.default for p in sig.parameters.values() if p.kind in kinds and p.name not in self.inputs}

    def resolve(self, name: str, params: dict[str, Any]) -> dict[str, Any]:
        """``params`` checked against ``name``'s parameters and completed with their defaults.

        Parameters
        ----------
        name : str
            A registered name.
        params : dict
            The keyword arguments to check, ``{parameter: value}``; the registry's ``inputs`` are
            not among them.

        Returns
        -------
        dict
            Every parameter of :meth:`parameters` with its value: the one given, else the default.

        Raises
        ------
        SpecdescError
            An unknown name, an unknown parameter (the message lists the known ones with their
            defaults), a required one missing, or a given value not of its declared type or range
            (:func:`check_types`; the defaults are not checked).

        Examples
        --------
        >>> from specdesc import SpecdescError
        >>> from specdesc.registry import Registry
        >>> widgets = Registry("widget")
        >>> widgets.add("box", lambda size=1, style="plain": None)
        >>> widgets.resolve("box", {"size": 3})
        {'size': 3, 'style': 'plain'}
        >>> try:
        ...     widgets.resolve("box", {"sise": 3})
        ... except SpecdescError as e:
        ...     print(e)
        widget 'box' has no parameter sise; its parameters: size=1, style='plain'. Did you mean 'size'?
        """
        known = self.parameters(name)
        unknown = sorted(set(params) - set(known))
        if unknown:
            close = [m for u in unknown for m in difflib.get_close_matches(u, list(known), n=1)]
            hint = f" Did you mean {close[0]!r}?" if len(unknown) == 1 and close else ""
            raise SpecdescError(
                f"{self.kind} {name!r} has no parameter {', '.join(unknown)}; "
                f"its parameters: {describe_parameters(known) or 'none'}.{hint}"
            )
        missing = [k for k, v in known.items() if v is REQUIRED and k not in params]
        if missing:
            raise SpecdescError(f"{self.kind} {name!r} needs {', '.join(missing)}")
        check_types(f"{self.kind} {name!r}", parameter_types(self.get(name)), params)
        return {**known, **params}

    def build(self, name: str, **params: Any) -> Any:
        """Instantiate (or call) the object registered as ``name``, its parameters checked first.

        Parameters
        ----------
        name : str
            A registered name.
        **params
            Its keyword arguments, checked by :meth:`resolve`; those left out take their defaults.

        Returns
        -------
        object
            ``obj(**params)``: an instance of a registered class, or what a registered function returns.

        Raises
        ------
        SpecdescError
            As :meth:`resolve`.

        Examples
        --------
        >>> from fractions import Fraction
        >>> from specdesc.registry import Registry
        >>> numbers = Registry("number")
        >>> numbers.add("fraction", Fraction)
        >>> numbers.build("fraction", numerator=3, denominator=6)
        Fraction(1, 2)
        """
        self.resolve(name, params)
        return self.get(name)(**params)

    def __contains__(self, name: object) -> bool:
        self._load_plugins()
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self.names())

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}, {self.names()})"


def describe_parameters(params: dict[str, Any]) -> str:
    """``a=1, b='x', c (required)``: a parameter list for messages and listings.

    Parameters
    ----------
    params : dict
        ``{parameter: default}``, as :meth:`Registry.parameters` gives it (:data:`REQUIRED` for none).

    Returns
    -------
    str
        ``name=repr(default)`` or ``name (required)`` for each parameter, in order, joined by
        commas (empty for no parameters).

    Examples
    --------
    >>> from specdesc.registry import REQUIRED, describe_parameters
    >>> print(describe_parameters({"k": 35, "mass": "voronoi", "mesh": REQUIRED}))
    k=35, mass='voronoi', mesh (required)
    """
    return ", ".join(f"{k} (required)" if v is REQUIRED else f"{k}={v!r}" for k, v in params.items())


# --- declared types: one check for every kind of plugin --------------------------------------------
def parameter_types(obj: Any) -> dict[str, Any]:
    """``{parameter: type}`` as ``obj``'s signature declares them (resolved annotations).

    ``obj`` is a class (its constructor's annotations, then its class annotations: a descriptor's
    fields), a function, or an object with a ``funcs`` mapping of functions (an operator, one
    function per kind of shape). Annotations that cannot be resolved are left out (not checked).

    Parameters
    ----------
    obj : class, function or object with a ``funcs`` mapping
        What a registry holds. A function is read through its ``__wrapped__`` chain; of several
        targets (a class's constructor and body, an operator's functions), the first to annotate a
        name wins.

    Returns
    -------
    dict
        ``{name: type hint}``, ``Annotated`` metadata kept, ``return`` and ``ClassVar`` ones left out.

    Examples
    --------
    >>> from typing import Annotated
    >>> from specdesc.registry import POSITIVE, parameter_types
    >>> def heat(mesh, t: Annotated[float, POSITIVE] = 1.0, *, normalize: bool = True) -> float:
    ...     return t
    >>> hints = parameter_types(heat)
    >>> sorted(hints), hints["normalize"]
    (['normalize', 't'], <class 'bool'>)
    """
    funcs = getattr(obj, "funcs", None)
    if isinstance(funcs, Mapping):
        targets = list(funcs.values())
    elif isinstance(obj, type):
        targets = [obj.__init__, obj]
    else:
        targets = [inspect.unwrap(obj)]
    out: dict[str, Any] = {}
    for t in targets:
        try:
            hints = typing.get_type_hints(t, include_extras=True)
        except Exception:  # an annotation naming something not importable here: not checked
            continue
        for k, v in hints.items():
            if k != "return" and typing.get_origin(v) is not typing.ClassVar:
                out.setdefault(k, v)
    return out


@dataclass(frozen=True)
class Range:
    """The range a numeric parameter takes, declared in its annotation:
    ``Annotated[float, Range(0, 1)]``; ``low``/``high`` None for no bound, ``open_low``/``open_high``
    to exclude the bound itself.

    Parameters
    ----------
    low : float, optional
        The lower bound (None: none).
    high : float, optional
        The upper bound (None: none).
    open_low : bool, default False
        Exclude ``low`` itself (``> low`` rather than ``>= low``).
    open_high : bool, default False
        Exclude ``high`` itself (``< high`` rather than ``<= high``).

    See Also
    --------
    type_problem : Where a range is checked, and its ``str`` says what was expected.

    Examples
    --------
    >>> from specdesc.registry import Range
    >>> unit = Range(0, 1, open_high=True)
    >>> str(unit), unit.holds(0), unit.holds(1)
    ('in [0, 1)', True, False)
    >>> str(Range(0, open_low=True))
    '> 0'
    """

    low: float | None = None
    high: float | None = None
    open_low: bool = False
    open_high: bool = False

    def __str__(self) -> str:
        if self.high is None:
            return f"{'>' if self.open_low else '>='} {self.low:g}"
        if self.low is None:
            return f"{'<' if self.open_high else '<='} {self.high:g}"
        return f"in {'(' if self.open_low else '['}{self.low:g}, {self.high:g}{')' if self.open_high else ']'}"

    def holds(self, v) -> bool:
        """Whether the number ``v`` is in the range.

        Parameters
        ----------
        v : int or float
            The value (anything that compares with the bounds).

        Returns
        -------
        bool
            True when ``v`` satisfies both bounds.

        Examples
        --------
        >>> from specdesc.registry import Range
        >>> at_least_one = Range(1)
        >>> at_least_one.holds(1), at_least_one.holds(0.5), at_least_one.holds(1e9)
        (True, False, True)
        """
        lo = self.low is None or (v > self.low if self.open_low else v >= self.low)
        hi = self.high is None or (v < self.high if self.open_high else v <= self.high)
        return bool(lo and hi)


#: the common ranges
POSITIVE = Range(0, open_low=True)
NON_NEGATIVE = Range(0)
AT_LEAST_ONE = Range(1)


def type_problem(hint: Any, value: Any) -> str | None:
    """None when ``value`` is of the declared type ``hint``, else what was expected ("true or false",
    "one of 'dmax', 'median'", "an integer", "a number > 0", ...). Types this does not know are not
    checked.

    Known: ``bool`` (a bool, numpy's too), ``int`` (an integer, not a bool), ``float`` (any real
    number but a bool), ``str``, ``Literal`` (one of its values, of the same type), tuples and lists
    (a tuple, list or array; the items are not checked), dicts and mappings, unions (``None`` for an
    optional one) and ``Annotated`` with :class:`Range` bounds.

    Parameters
    ----------
    hint : type hint
        The declared type, as :func:`parameter_types` gives it.
    value : object
        The value to check.

    Returns
    -------
    str or None
        None when the value fits (or the type is not one this knows), else what was expected, in
        words that follow "must be".

    Examples
    --------
    >>> from typing import Annotated, Literal
    >>> from specdesc.registry import POSITIVE, type_problem
    >>> type_problem(bool, "no"), type_problem(bool, False)
    ('true or false', None)
    >>> type_problem(Literal["dmax", "median"], "mean")
    "one of 'dmax', 'median'"
    >>> type_problem(Annotated[float, POSITIVE] | None, -1)
    'a number > 0 or null'
    """
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin is Annotated:
        want = type_problem(args[0], value)
        if want is not None:
            return want
        bad = [r for r in args[1:] if isinstance(r, Range) and not r.holds(value)]
        if bad:
            kind = "an integer" if args[0] is int else "a number"
            return f"{kind} {bad[0]}"
        return None
    if origin is Union or origin is types.UnionType:
        if value is None and type(None) in args:
            return None
        wants = [type_problem(a, value) for a in args if a is not type(None)]
        if any(w is None for w in wants):
            return None
        return " or ".join(wants + (["null"] if type(None) in args else []))
    if origin is Literal:
        import numpy as np

        v = int(value) if isinstance(value, np.integer) else value  # a numpy integer is its int
        if any(v == a and type(v) is type(a) for a in args):
            return None
        return "one of " + ", ".join(map(repr, args))
    import numpy as np  # the registry itself needs no numpy; values from arrays are numpy scalars

    if hint is bool:
        return None if isinstance(value, (bool, np.bool_)) else "true or false"
    if hint is int:
        return None if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)) \
            else "an integer"
    if hint is float:
        ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))
        return None if ok else "a number"
    if hint is str:
        return None if isinstance(value, str) else "a string"
    if hint in (tuple, list) or origin in (tuple, list):
        return None if isinstance(value, (tuple, list, np.ndarray)) else "a list"
    if hint is dict or origin in (dict, Mapping):
        return None if isinstance(value, Mapping) else "a mapping"
    return None


def check_types(owner: str, types_: dict[str, Any], params: dict[str, Any]) -> None:
    """Raise SpecdescError naming ``owner``, the parameter and the value when a value in ``params``
    is not of its declared type (``types_``, from :func:`parameter_types`).

    Parameters
    ----------
    owner : str
        Whose parameters these are, for the message (``"descriptor 'lesi'"``).
    types_ : dict
        ``{parameter: type hint}``; a parameter not in it is not checked.
    params : dict
        ``{parameter: value}`` to check, in order: the first wrong one is reported.

    Raises
    ------
    SpecdescError
        ``"<owner>: <parameter> must be <what type_problem expects>, got <value>"``.

    Examples
    --------
    >>> from specdesc import SpecdescError
    >>> from specdesc.registry import check_types
    >>> check_types("descriptor 'toy'", {"k": int, "normalize": bool}, {"k": 35, "other": "x"})  # fine
    >>> try:
    ...     check_types("descriptor 'toy'", {"k": int, "normalize": bool}, {"normalize": "no"})
    ... except SpecdescError as e:
    ...     print(e)
    descriptor 'toy': normalize must be true or false, got 'no'
    """
    for k, v in params.items():
        if k in types_:
            want = type_problem(types_[k], v)
            if want is not None:
                raise SpecdescError(f"{owner}: {k} must be {want}, got {v!r}")
