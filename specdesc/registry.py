"""A small name -> object registry with entry-point plugins and one parameter check.

Built-in descriptors, operators, datasets and perturbations register themselves with a decorator;
third-party packages add theirs through the entry-point group given to the registry (for
descriptors: ``specdesc.descriptors``), loaded lazily the first time a name is looked up or listed.

A registered object's parameters are the keyword parameters of its signature (a class's
constructor, a function's keyword arguments), less the ``inputs`` the caller passes itself (an
operator's mesh, a perturbation's mesh and seed). :meth:`Registry.resolve` and
:meth:`Registry.build` check keyword arguments against them, so that every kind of plugin refuses
an unknown parameter with the same message, listing the known ones with their defaults.
"""

from __future__ import annotations

import difflib
import inspect
import logging
from importlib.metadata import entry_points
from typing import Any, Callable, Iterator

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

    def __init__(self, kind: str, entry_point_group: str | None = None, *, inputs: tuple[str, ...] = ()):
        self.kind = kind
        self.entry_point_group = entry_point_group
        self.inputs = tuple(inputs)
        self._items: dict[str, Any] = {}
        self._plugins_loaded = entry_point_group is None

    def register(self, name: str) -> Callable[[Any], Any]:
        """Decorator registering ``obj`` under ``name``; a duplicate name is an error.

        A registered class gets its registry key as the class attribute ``name``.
        """

        def deco(obj: Any) -> Any:
            self.add(name, obj)
            if isinstance(obj, type):
                obj.name = name
            return obj

        return deco

    def add(self, name: str, obj: Any) -> None:
        """Register ``obj`` under ``name`` (lowercase); raises on a duplicate."""
        if not isinstance(name, str) or not name or name != name.lower():
            raise SpecdescError(f"{self.kind} names must be non-empty lowercase strings, got {name!r}")
        if name in self._items and self._items[name] is not obj:
            raise SpecdescError(f"a {self.kind} named {name!r} is already registered ({self._items[name]!r})")
        self._items[name] = obj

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
