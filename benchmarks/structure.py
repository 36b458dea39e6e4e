"""Figures of the code's structure, for comparing two checkouts (a redesign's before and after).

    python benchmarks/structure.py [ROOT ...]      # default: this checkout
    PYTHONPATH=ROOT python benchmarks/structure.py --trace   # the checkout on the path, at run time

For each checkout: lines of ``experiments/`` (and of its reports and tasks), the five largest modules
and longest functions of ``specdesc/`` and ``experiments/``, the places that check ``n_eigs`` (a
comparison or an error naming it), the places that resolve or default an operator's parameters (a
call of an operator's or registry's ``resolve``, an ``OperatorSpec.make``, or a filter of
``operator_params`` values), and the import cycles among the project's modules (every import,
late ones too, relative ones resolved).

``--trace`` counts, at run time, how often the operator's parameters are resolved (an operator's or
the operator registry's ``resolve``) and how often a descriptor's ``n_eigs`` is checked, while one
descriptor (Shape-DNA on the robust operator, as ``descriptor=shapedna descriptor.operator=robust``
makes it) is built and run serially over two shapes: the number of times the request is re-made.
"""

from __future__ import annotations

import ast
import re
import sys
from pathlib import Path


def python_files(root: Path, folder: str) -> list[Path]:
    return sorted(p for p in (root / folder).rglob("*.py") if "__pycache__" not in p.parts)


def lines(paths) -> int:
    return sum(len(p.read_text().splitlines()) for p in paths)


def functions(root: Path) -> list[tuple[int, str]]:
    out = []
    for p in python_files(root, "specdesc") + python_files(root, "experiments"):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                out.append((node.end_lineno - node.lineno + 1, f"{p.relative_to(root)}:{node.name}"))
    return sorted(out, reverse=True)


def grep(root: Path, pattern: str, also: str | None = None) -> list[str]:
    """``file:line`` of the code lines (comments, docstrings and messages' continuations aside) matching."""
    rx, rx2 = re.compile(pattern), re.compile(also) if also else None
    hits = []
    for p in python_files(root, "specdesc") + python_files(root, "experiments"):
        for i, line in enumerate(p.read_text().splitlines(), 1):
            code = line.split("#", 1)[0]
            if code.strip().startswith(("f\"", "\"", "'", "f'")):
                continue
            if rx.search(code) and (rx2 is None or rx2.search(code)):
                hits.append(f"{p.relative_to(root)}:{i}")
    return hits


def import_edges(root: Path, top_level_only: bool = False) -> dict[str, set[str]]:
    """module -> the project modules (of ``specdesc`` and ``experiments``) it imports, relative imports
    resolved; with ``top_level_only``, only the imports at a module's top level (not the late ones)."""
    mods = {}
    for pkg in ("specdesc", "experiments"):
        for p in python_files(root, pkg):
            mods[".".join(p.relative_to(root).with_suffix("").parts).removesuffix(".__init__")] = p
    edges = {m: set() for m in mods}
    for m, p in mods.items():
        here = m.split(".") if p.name == "__init__.py" else m.split(".")[:-1]
        tree = ast.parse(p.read_text())
        for node in (tree.body if top_level_only else ast.walk(tree)):
            if isinstance(node, ast.ImportFrom):
                base = here[: len(here) - node.level + 1] if node.level else []
                target = ".".join(base + ([node.module] if node.module else [])) if node.level else node.module
                cands = [target] + [f"{target}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                cands = [a.name for a in node.names]
            else:
                continue
            edges[m] |= {c for c in cands if c in mods and c != m and not c.startswith(m + ".")}
    return edges


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The import cycles of a module graph: its strongly connected components of more than one module
    (Tarjan's algorithm), each sorted."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10000))
    try:
        for v in edges:
            if v not in index:
                visit(v)
    finally:
        sys.setrecursionlimit(limit)
    return found


def report(root: Path) -> None:
    exp = python_files(root, "experiments")
    parts = {sub: lines(p for p in exp if f"/{sub}/" in str(p)) for sub in ("reports", "tasks")}
    print(f"== {root}")
    print(f"lines in experiments/: {lines(exp)} in {len(exp)} files"
          + "".join(f"; {k}/: {v}" for k, v in parts.items() if v))
    mods = sorted(((len(p.read_text().splitlines()), str(p.relative_to(root)))
                   for p in python_files(root, "specdesc") + exp), reverse=True)
    print("largest modules:", ", ".join(f"{m} {n}" for n, m in mods[:5]))
    print("longest functions:", ", ".join(f"{f} {n}" for n, f in functions(root)[:5]))
    n_eigs = grep(root, r"n_eigs", r"raise|check_positive_int|<|>")
    print(f"n_eigs checked: {len(n_eigs)}: {', '.join(n_eigs)}")
    ops = grep(root, r"get_operator\([^)]*\)\.resolve\(|op\.resolve\(|OPERATORS\.resolve\(|OperatorSpec\.make\(|"
                     r"self\.resolve\(params|operator_params.*if v is not None")
    print(f"operator parameters resolved or defaulted: {len(ops)}: {', '.join(ops)}")
    print(f"import cycles: {cycles(import_edges(root)) or 'none'}")


def trace() -> None:
    import specdesc
    from specdesc import registry
    from specdesc.datasets import Synthetic

    ops = specdesc.OPERATORS.get("robust")
    counts = {"operator resolved": 0, "n_eigs checked": 0}
    real_resolve = registry.Registry.resolve
    real_op_resolve = type(ops).resolve

    def reg_resolve(self, name, params):  # an operator's resolve goes through here too: counted there
        return real_resolve(self, name, params)

    def op_resolve(self, params, kind=None):
        counts["operator resolved"] += 1
        return real_op_resolve(self, params, kind)

    import specdesc.descriptors.base as dbase

    real_check = dbase.check_positive_int

    def check(owner, name, minimum=1):
        if name == "n_eigs":
            counts["n_eigs checked"] += 1
        return real_check(owner, name, minimum)

    registry.Registry.resolve, type(ops).resolve, dbase.check_positive_int = reg_resolve, op_resolve, check
    try:
        try:  # the batch pipeline's module: specdesc.pipeline since the redesign, specdesc.compute before
            import specdesc.pipeline as run
        except ImportError:
            import specdesc.compute as run
        d = specdesc.build_descriptor("shapedna", operator="robust")
        run.compute_features(Synthetic(n_classes=1, per_class=2), {"shapedna": d}, cache=False, n_jobs=1)
    finally:
        registry.Registry.resolve, type(ops).resolve, dbase.check_positive_int = real_resolve, real_op_resolve, real_check
    print(f"{specdesc.__file__}: " + ", ".join(f"{k} {v} times" for k, v in counts.items())
          + " (building one descriptor and describing two shapes)")


if __name__ == "__main__":
    if sys.argv[1:] == ["--trace"]:
        trace()
    else:
        for arg in sys.argv[1:] or [str(Path(__file__).resolve().parents[1])]:
            report(Path(arg))
