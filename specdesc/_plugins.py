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


#: plugin modules imported by :func:`load_plugins` in this process, each with the folder put first on the
#: search path for it: every worker process of a dataset run imports the same ones (:func:`ensure_plugins`)
_LOADED: dict[str, str] = {}


def load_plugins(names, *, search: str | None = None) -> list[str]:
    """Import plugin modules by name, ``search`` (default: the working directory) first on the search
    path, and remember them: :func:`specdesc.compute_features` imports the same modules in each of its
    worker processes before any work there, so that an operator, a transformation or a dataset they
    register is known in every process that computes. An import that fails is an error naming the
    module.

    Parameters
    ----------
    names : str or iterable of str
        Module names (``"my_operator"``, ``"lab.plugins"``); blanks are skipped.
    search : str, optional
        A folder put first on ``sys.path`` for the imports (default: the working directory).

    Returns
    -------
    list of str
        The names imported.

    Raises
    ------
    SpecdescError
        A module that cannot be imported, with the reason.

    Examples
    --------
    >>> load_plugins("json")  # any importable module; a plugin registers itself when imported
    ['json']
    >>> loaded_plugins()["json"] == __import__("os").getcwd()
    True
    """
    import os
    import sys

    from .errors import SpecdescError

    names = [str(n).strip() for n in ([names] if isinstance(names, str) else names) if str(n).strip()]
    folder = os.path.abspath(search or os.getcwd())
    if names and folder not in sys.path:
        sys.path.insert(0, folder)
    for name in names:
        try:
            importlib.import_module(name)
        except Exception as exc:
            raise SpecdescError(f"plugin module {name!r} could not be imported ({type(exc).__name__}: {exc}); it "
                                f"must be importable from {folder} or PYTHONPATH") from exc
        _LOADED.setdefault(name, folder)
    return names


def loaded_plugins() -> dict[str, str]:
    """The plugin modules :func:`load_plugins` imported in this process (name -> search folder)."""
    return dict(_LOADED)


def ensure_plugins(plugins: dict[str, str] | None) -> None:
    """In a worker process: import the parent's plugin modules (:func:`loaded_plugins`) not imported yet."""
    import sys

    for name, folder in (plugins or {}).items():
        if name in _LOADED:
            continue
        if folder and folder not in sys.path:
            sys.path.insert(0, folder)
        importlib.import_module(name)
        _LOADED[name] = folder
