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
