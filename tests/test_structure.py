"""The package's structure: the spectrum subpackage imports every standard way, the batch engine
does not go through the notebook API, and the library knows nothing of Hydra."""

import ast
import importlib
from pathlib import Path

import specdesc

PKG = Path(specdesc.__file__).parent


def imports_of(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            out.add("." * node.level + (node.module or ""))
    return out


def test_spectrum_subpackage_imports_in_every_form():
    import specdesc.spectrum.backend as be  # noqa: F401  (raised ImportError when a function shadowed it)
    from hydra.utils import get_class

    assert importlib.import_module("specdesc.spectrum").__name__ == "specdesc.spectrum"
    assert specdesc.spectrum.SpectrumCache is get_class("specdesc.spectrum.SpectrumCache")
    assert callable(be.eigensolve) and callable(specdesc.compute_spectrum)


def test_batch_engine_and_api_both_call_spectrum_not_each_other():
    assert not any("api" in m for m in imports_of(PKG / "pipeline.py"))
    assert ".spectrum.request" in imports_of(PKG / "pipeline.py") and ".spectrum.request" in imports_of(PKG / "api.py")
    assert not any("descriptor" in m for m in imports_of(PKG / "spectrum" / "request.py"))


def test_library_is_free_of_hydra():
    for f in PKG.rglob("*.py"):
        assert not {m for m in imports_of(f) if m.split(".")[0] in ("hydra", "omegaconf")}, f


# --- the import graph, the layers, and the thin experiments layer (issue 23) ---------------------------
ROOT = PKG.parent
#: specdesc's layers, low to high: a module imports only from its own layer or below
LAYERS = [
    {"errors", "_optional", "store", "registry", "_plugins"},
    {"mesh"},
    {"operators"},
    {"spectrum"},
    {"descriptors", "perturbations"},
    {"datasets", "features", "feature_cache", "caches", "evaluation"},
    {"pipeline", "fitting", "api", "testing", "sklearn", "plotting"},
    {"__init__", "__main__"},
]


def _load_structure():
    """benchmarks/structure.py, the one place that parses the import graph and finds its cycles."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("_structure", ROOT / "benchmarks" / "structure.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


_structure = _load_structure()


def _edges(top_level_only: bool) -> dict[str, set[str]]:
    return _structure.import_edges(ROOT, top_level_only=top_level_only)


_cycles = _structure.cycles


def test_the_cycle_search_finds_a_cycle_and_only_cycles():
    """A three-module cycle with a tail, a self-contained pair, and a chain: the cycle search must tell them
    apart (the structure tests below rely on it finding what is there)."""
    edges = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set(), "e": {"f"}, "f": {"e"}, "g": {"a"}}
    assert sorted(_cycles(edges)) == [["a", "b", "c"], ["e", "f"]]
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": set()}) == []


def test_no_import_cycle_even_inside_packages_and_through_late_imports():
    assert _cycles(_edges(top_level_only=False)) == []


def test_no_module_imports_a_higher_layer():
    layer = {name: i for i, names in enumerate(LAYERS) for name in names}
    bad = []
    for m, targets in _edges(top_level_only=False).items():
        if not m.startswith("specdesc"):
            continue
        assert all(not t.startswith("experiments") for t in targets), f"{m} imports the application: {targets}"
        own = layer[(m.split(".") + ["__init__"])[1]]
        for t in targets:
            other = layer[(t.split(".") + ["__init__"])[1]]
            if other > own:
                bad.append(f"{m} -> {t}")
    assert not bad, bad


def test_a_plugin_registers_through_its_family_base_not_the_package():
    """The registries live in <family>/base.py; a plugin module never imports its package's __init__."""
    for family in ("descriptors", "operators", "perturbations", "datasets"):
        for p in (PKG / family).glob("*.py"):
            if p.name == "__init__.py":
                continue
            for node in ast.walk(ast.parse(p.read_text())):
                if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module is None:
                    names = [a.name for a in node.names]
                    assert all((PKG / family / f"{n}.py").exists() for n in names), f"{p}: from . import {names}"
    for family in ("descriptors", "operators", "perturbations", "datasets"):
        assert (PKG / family / "base.py").is_file()


def test_the_experiments_layer_is_thin():
    """No report imports another report or a task; no report or task names a descriptor or a
    transformation in code (the config does); no library function takes a config object."""
    from specdesc import DESCRIPTORS
    from specdesc.perturbations import PERTURBATIONS

    edges = _edges(top_level_only=False)
    for m, targets in edges.items():
        if m.startswith(("experiments.reports.", "experiments.tasks.")):
            assert not {t for t in targets if t.startswith(("experiments.reports.", "experiments.tasks."))}, m
    names = set(DESCRIPTORS.names()) | set(PERTURBATIONS.names())
    for p in [*(ROOT / "experiments" / "reports").glob("*.py"), *(ROOT / "experiments" / "tasks").glob("*.py")]:
        literals = {n.value for n in ast.walk(ast.parse(p.read_text())) if isinstance(n, ast.Constant)
                    and isinstance(n.value, str)}
        assert not literals & names, f"{p.name} names {sorted(literals & names)}"
    for p in PKG.rglob("*.py"):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                args = [a.arg for a in node.args.args + node.args.kwonlyargs]
                assert not {"cfg", "config", "dcfg", "pcfg"} & set(args), f"{p}:{node.name} takes a config"
