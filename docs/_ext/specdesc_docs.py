"""What the specdesc documentation generates from the code, so that it cannot drift, and what it checks.

* ``generated/api.rst``: the API reference, a page per public module and, through autosummary, a page
  per public name (every name of each public module's ``__all__``, each on the page of the first
  module that exports it: the top-level ``specdesc`` first).
* ``generated/configuration.rst``: every descriptor, operator, dataset and transformation with its
  parameters, types and defaults, read from the registries (the Hydra nodes are made from the same
  signatures), and every config group of ``conf/`` with its options and their defaults.
* A warning (an error under ``-W``) for a documented function whose ``Parameters`` section does not
  list exactly its signature's parameters, and, when the build finishes, for a public name without a
  page.
"""

from __future__ import annotations

import importlib
import inspect
import re
from pathlib import Path

from sphinx.util import logging

log = logging.getLogger(__name__)

#: the public modules, in the order their names are claimed
PUBLIC = ["specdesc", "specdesc.mesh", "specdesc.operators", "specdesc.spectrum", "specdesc.descriptors",
          "specdesc.datasets", "specdesc.perturbations", "specdesc.pipeline", "specdesc.features",
          "specdesc.feature_cache", "specdesc.caches", "specdesc.evaluation", "specdesc.evaluation.tuning",
          "specdesc.fitting", "specdesc.plotting", "specdesc.sklearn", "specdesc.testing", "specdesc.registry", "specdesc.store"]


def public_names(modname: str) -> list[str]:
    mod = importlib.import_module(modname)
    names = getattr(mod, "__all__", None)
    if names is None:
        names = [n for n, v in vars(mod).items() if not n.startswith("_") and not inspect.ismodule(v)
                 and getattr(v, "__module__", modname) == modname and (inspect.isfunction(v) or inspect.isclass(v))]
    return list(names)


def api_layout() -> dict[str, list[str]]:
    """module -> the names documented on its page (each public object once, where first exported)."""
    seen: dict = {}
    out = {}
    for m in PUBLIC:
        mod = importlib.import_module(m)
        mine = []
        for n in public_names(m):
            obj = getattr(mod, n)
            key = id(obj) if (inspect.isclass(obj) or inspect.isfunction(obj)) else (m, n)  # data: each module's own
            if key in seen:
                continue
            seen[key] = f"{m}.{n}"
            mine.append(n)
        out[m] = mine
    return out


def write_api(gen: Path) -> None:
    lines = ["API reference", "=============", "",
             "Every public name of specdesc, on the page of the first module that exports it (the top-level",
             "package first). Plain keyword arguments throughout: nothing here needs Hydra.", "",
             ".. toctree::", "   :maxdepth: 1", ""]
    for m, names in api_layout().items():
        lines.append(f"   api/{m}")
        page = [m, "=" * len(m), "", f".. automodule:: {m}", "   :no-members:", "", f".. currentmodule:: {m}", ""]
        if names:
            page += [".. autosummary::", "   :toctree: .", "", *[f"   {n}" for n in names], ""]
        (gen / "api").mkdir(parents=True, exist_ok=True)
        _write(gen / "api" / f"{m}.rst", "\n".join(page))
    _write(gen / "api.rst", "\n".join(lines) + "\n")


def _write(path: Path, text: str) -> None:
    """Write only when changed (Sphinx rebuilds what changed)."""
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)


def _table(rows: list[list[str]], header: list[str]) -> list[str]:
    out = [".. list-table::", "   :header-rows: 1", ""]
    for r in [header, *rows]:
        out.append("   * - " + _cell(r[0]))
        out += [f"     - {_cell(c)}" for c in r[1:]]
    return out + [""]


def _cell(x) -> str:
    s = str(x).replace("\n", " ").strip() or " "
    return s.replace("*", r"\*").replace("|", r"\|").replace("`", "'")


#: how the configuration reference names a plain type
_PLAIN = {bool: "true or false", int: "integer", float: "number", str: "string", list: "list", tuple: "list",
          dict: "mapping"}


def _typename(t) -> str:
    """A declared type as the configuration reference shows it: a Literal's choices, an Annotated range, a
    union spelt out (``one of 'voronoi', 'barycentric', 'full'``; ``number > 0 or null``)."""
    import types
    import typing

    from specdesc.registry import Range

    origin, args = typing.get_origin(t), typing.get_args(t)
    if origin is typing.Literal:
        return "one of " + ", ".join(map(repr, args))
    if origin is typing.Annotated:
        ranges = [str(r) for r in args[1:] if isinstance(r, Range)]
        return " ".join([_typename(args[0]), *ranges])
    if origin is typing.Union or origin is types.UnionType:
        parts = [_typename(a) for a in args if a is not type(None)]
        return " or ".join(parts + (["null"] if type(None) in args else []))
    if origin in _PLAIN:
        return _PLAIN[origin]
    if t in _PLAIN:
        return _PLAIN[t]
    s = getattr(t, "__name__", None) or str(t)
    return re.sub(r"typing\.|<class '([^']*)'>", r"\1", s)


def _params(fn, skip=("self",)) -> list[list[str]]:
    from specdesc.registry import parameter_types

    try:
        types = parameter_types(fn)
    except Exception:
        types = {}
    rows = []
    for p in inspect.signature(fn).parameters.values():
        if p.name in skip or p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue
        default = "(required)" if p.default is inspect.Parameter.empty else repr(p.default)
        rows.append([p.name, _typename(types.get(p.name, p.annotation if p.annotation is not p.empty else "")),
                     default])
    return rows


def _first(doc: str | None) -> str:
    doc = inspect.cleandoc(doc or "")
    return doc.split("\n\n")[0].replace("\n", " ")


def write_configuration(gen: Path, conf: Path) -> None:
    from specdesc import DESCRIPTORS, OPERATORS
    from specdesc.datasets import DATASETS
    from specdesc.operators import get_operator
    from specdesc.perturbations import PERTURBATIONS

    L = ["Command line and configuration", "==============================", "",
         "Generated from the registries and from ``conf/`` when the site is built: what is listed here is what",
         "``python run.py`` (or ``specdesc run``) accepts. Every registered descriptor, dataset and",
         "transformation gets its Hydra node from its signature, so a plugin appears here as the built-ins do.", "",
         "Descriptors", "-----------", "",
         "``descriptor=NAME``, its parameters ``descriptor.params.P=V``, a named setting",
         "``descriptor.setting=S``, its operator ``descriptor.operator=OP`` and that operator's parameters",
         "``descriptor.operator_params.P=V``; ``experiment=tuning`` searches its grid.", ""]
    for name in DESCRIPTORS.names():
        cls = DESCRIPTORS.get(name)
        L += [f".. _descriptor-{name}:", "", f"``{name}``: {cls.label or name}", "~" * (len(name) + 6 + len(cls.label or name)), "",
              _first(cls.__doc__), "",
              f"Reads ``{cls.default_operator}``" + (" with eigenvectors" if cls.needs_vectors else "")
              + f"; operators it can read: {', '.join(cls.operators())}. Source: {cls.reference or 'specdesc'}.", ""]
        L += _table(_params(cls.__init__), ["parameter", "type", "default"])
        if cls.search_space:
            L += _table([[a, ", ".join(map(str, v))] for a, v in cls.search_space.items()], ["tuning axis", "values"])
        if cls.named_settings:
            L += _table([[s, ", ".join(f"{k}={v!r}" for k, v in p.items())] for s, p in cls.named_settings.items()],
                        ["named setting", "parameters"])
    L += ["Operators", "---------", "", "``descriptor.operator=NAME``; the parameters per kind of shape:", ""]
    for name in OPERATORS.names():
        op = get_operator(name)
        for kind in op.kinds:
            fn = op.funcs[kind]
            rows = [r for r in _params(fn) if r[0] in op.parameters(kind)]
            title = f"``{name}`` on a {'point cloud' if kind == 'pointcloud' else kind}"
            L += [title, "~" * len(title), "", _first(fn.__doc__), ""]
            L += _table(rows, ["parameter", "type", "default"]) if rows else ["(no parameters)", ""]
    L += ["Datasets", "--------", "", "``dataset=NAME`` and ``dataset.params.P=V``:", ""]
    for name in DATASETS.names():
        cls = DATASETS.get(name)
        L += [f"``{name}``", "~" * (len(name) + 4), "", _first(cls.__doc__), ""]
        L += _table(_params(cls.__init__), ["parameter", "type", "default"])
    L += ["Transformations", "---------------", "",
          "``task=robustness perturbation=NAME`` and the benchmark's ``task.transformations=[...]``:", ""]
    for name in PERTURBATIONS.names():
        fn = PERTURBATIONS.get(name)
        L += [f"``{name}``", "~" * (len(name) + 4), "", _first(fn.__doc__), ""]
        rows = [r for r in _params(fn) if r[0] in PERTURBATIONS.parameters(name)]
        L += _table(rows, ["parameter", "type", "default"]) if rows else ["(no parameters)", ""]
    L += ["Config groups", "-------------", "",
          "Each option of each group under ``conf/`` with its keys, defaults and comments (``GROUP=OPTION``).", ""]
    for group in sorted(p for p in conf.iterdir() if p.is_dir()):
        L += [f"``{group.name}``", "~" * (len(group.name) + 4), ""]
        for f in sorted(group.glob("*.yaml")):
            L += [f"``{group.name}={f.stem}``", "", ".. code-block:: yaml", ""]
            L += ["   " + line for line in f.read_text().rstrip().splitlines()] + [""]
    L += ["The primary config, ``conf/config.yaml``:", "", ".. code-block:: yaml", ""]
    L += ["   " + line for line in (conf / "config.yaml").read_text().rstrip().splitlines()] + [""]
    _write(gen / "configuration.rst", "\n".join(L) + "\n")


def generate(app, config=None) -> None:
    src = Path(app.srcdir)
    gen = src / "generated"
    gen.mkdir(exist_ok=True)
    write_api(gen)
    write_configuration(gen, src.parent / "conf")


_SECTION = re.compile(r"^(\w[\w ]*)\n-{3,}\s*$", re.M)


def documented_parameters(lines: list[str]) -> list[str] | None:
    """The names of the numpydoc ``Parameters`` section of a docstring (None: it has none)."""
    text = "\n".join(lines)
    m = re.search(r"^Parameters\n-{3,}\n(.*?)(?=^\w[\w ]*\n-{3,}\n|\Z)", text, re.M | re.S)
    if not m:
        return None
    names = []
    for line in m.group(1).splitlines():
        if line and not line[0].isspace():
            head = line.split(" : ")[0].strip()
            names += [n.strip() for n in head.split(",") if n.strip()]
    return names


def parameter_mismatch(obj, lines: list[str], what: str = "function") -> str | None:
    """How the ``Parameters`` section of ``obj``'s docstring (``lines``) differs from its signature
    (a class: its constructor's), or None when it matches or there is no such section."""
    doc = documented_parameters(list(lines))
    if doc is None:
        return None
    target = obj.__init__ if what == "class" else obj
    try:
        sig = inspect.signature(target)
    except (TypeError, ValueError):
        return None
    params = [p for p in sig.parameters.values() if p.name not in ("self", "cls")]
    named = {p.name for p in params}
    documented = {d.lstrip("*") for d in doc}
    missing = [p.name for p in params if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD) and p.name not in documented]
    extra = [d for d in doc if d.lstrip("*") not in named]
    if not missing and not extra:
        return None
    return ("its Parameters section does not match its signature"
            + (f"; not documented: {', '.join(missing)}" if missing else "")
            + (f"; not in the signature: {', '.join(extra)}" if extra else ""))


def check_parameters(app, what, name, obj, options, lines) -> None:
    if what not in ("function", "method", "class") or not name.startswith("specdesc"):
        return
    fault = parameter_mismatch(obj, lines, what)
    if fault:
        log.warning(f"{name}: {fault}", type="specdesc", subtype="parameters")


def check_pages(app, exc) -> None:
    if exc is not None or app.builder.name != "html":
        return
    api = Path(app.srcdir) / "generated" / "api"
    for m, names in api_layout().items():
        for n in names:
            if not (api / f"{m}.{n}.rst").is_file():
                log.warning(f"{m}.{n} is public (in {m}.__all__) but has no page in the API reference",
                            type="specdesc", subtype="pages")


def setup(app):
    app.connect("config-inited", generate)  # before autosummary makes the stubs (at builder-inited)
    app.connect("autodoc-process-docstring", check_parameters)
    app.connect("build-finished", check_pages)
    return {"parallel_read_safe": True, "version": "1"}
