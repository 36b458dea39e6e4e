"""Import helper for optional dependencies: one clear message naming what to install."""

from __future__ import annotations

import importlib
from types import ModuleType

from .errors import SpecdescError


def require(module: str, package: str | None = None, purpose: str | None = None) -> ModuleType:
    """Import ``module`` or raise a SpecdescError saying which package to ``pip install``."""
    try:
        return importlib.import_module(module)
    except ImportError:
        pkg = package or module
        what = f" for {purpose}" if purpose else ""
        raise SpecdescError(f"the optional package {pkg!r} is needed{what}: pip install {pkg}") from None


def available(module: str) -> bool:
    try:
        importlib.import_module(module)
        return True
    except ImportError:
        return False
