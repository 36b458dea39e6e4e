"""A small name -> object registry with entry-point plugins.

Built-in descriptors register themselves with a decorator; third-party packages add theirs
through the entry-point group given to the registry (for descriptors: ``specdesc.descriptors``),
loaded lazily the first time a name is looked up or listed.
"""

from __future__ import annotations

import difflib
import logging
from importlib.metadata import entry_points
from typing import Any, Callable, Iterator

from .errors import SpecdescError

log = logging.getLogger(__name__)


class Registry:
    """Maps lowercase names to objects (classes or functions).

    Parameters
    ----------
    kind : str
        What the registry holds ("descriptor", "operator", ...), used in messages.
    entry_point_group : str, optional
        Entry-point group scanned once, lazily, for third-party objects.
    """

    def __init__(self, kind: str, entry_point_group: str | None = None):
        self.kind = kind
        self.entry_point_group = entry_point_group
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

    def build(self, name: str, **params: Any) -> Any:
        """Instantiate (or call) the object registered as ``name`` with keyword parameters."""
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
