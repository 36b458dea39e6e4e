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
        """

        def deco(obj: Any) -> Any:
            self.add(name, obj, **meta)
            if isinstance(obj, type):
                obj.name = name
            return obj

        return deco

    def add(self, name: str, obj: Any, **meta: Any) -> None:
        """Register ``obj`` under ``name`` (lowercase); raises on a duplicate."""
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
        (a class's ``label`` and ``reference`` attributes count too)."""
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
        a name that is not registered is its own label."""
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
        """The object registered as ``name``; an unknown name lists the known ones."""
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
        """Every registered name, sorted."""
        self._load_plugins()
        return sorted(self._items)

    # --- parameters: one check for every kind of plugin ------------------------------------------
    def parameters(self, name: str) -> dict[str, Any]:
        """``{parameter: default}`` of ``name``'s signature (:data:`REQUIRED` where there is none).

        An object wrapping a function (``__wrapped__``, as :func:`functools.wraps` sets) is read
        through to the function.
        """
        sig = inspect.signature(self.get(name))
        kinds = (inspect.Parameter.KEYWORD_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
        return {p.name: p.default for p in sig.parameters.values() if p.kind in kinds and p.name not in self.inputs}

    def resolve(self, name: str, params: dict[str, Any]) -> dict[str, Any]:
        """``params`` checked against ``name``'s parameters and completed with their defaults.

        Raises
        ------
        SpecdescError
            An unknown parameter (the message lists the known ones with their defaults), or a
            required one missing.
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
        """Instantiate (or call) the object registered as ``name``, its parameters checked first."""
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
    """``a=1, b='x', c (required)``: a parameter list for messages and listings."""
    return ", ".join(f"{k} (required)" if v is REQUIRED else f"{k}={v!r}" for k, v in params.items())


# --- declared types: one check for every kind of plugin --------------------------------------------
def parameter_types(obj: Any) -> dict[str, Any]:
    """``{parameter: type}`` as ``obj``'s signature declares them (resolved annotations).

    ``obj`` is a class (its constructor's annotations, then its class annotations: a descriptor's
    fields), a function, or an object with a ``funcs`` mapping of functions (an operator, one
    function per kind of shape). Annotations that cannot be resolved are left out (not checked).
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
    to exclude the bound itself."""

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
    checked."""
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
    is not of its declared type (``types_``, from :func:`parameter_types`)."""
    for k, v in params.items():
        if k in types_:
            want = type_problem(types_[k], v)
            if want is not None:
                raise SpecdescError(f"{owner}: {k} must be {want}, got {v!r}")
