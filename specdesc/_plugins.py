"""Built-in plugins register themselves like external ones: each family's package imports all its modules."""

from __future__ import annotations

import importlib
import pkgutil


def import_submodules(package: str, path) -> list[str]:
    """Import every module of ``package`` (at ``path``) but ``base`` and private ones, so that each
    built-in plugin's own file is the one place it is registered (a new file needs no import line)."""
    names = sorted(m.name for m in pkgutil.iter_modules(path) if not m.name.startswith("_") and m.name != "base")
    for name in names:
        importlib.import_module(f"{package}.{name}")
    return names
