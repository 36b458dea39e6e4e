"""Every public function, class and method has a numpydoc docstring with its Parameters, its Returns
and an Example (issue 34), checked by numpydoc's own validator.

The public names are those of the API reference (``docs/_ext/specdesc_docs.api_layout``): each name of
each public module's ``__all__``, and the public methods of each public class, its own and those it
inherits from specdesc's classes (the reference shows both). Checks, as numpydoc names them:

* GL08: there is a docstring (properties too, which are documented as attributes: this check only);
* PR01: every parameter is documented; PR02: no documented parameter is missing from the signature;
* RT01: a function that returns something has a Returns (or Yields) section;
* EX01: there is an Examples section (whose examples :mod:`tests.test_doctests` runs).

Registries and constants are data, not functions: they are documented on their module's page.
"""

import importlib
import inspect
import sys
from pathlib import Path

import pytest

validate = pytest.importorskip("numpydoc.validate", reason="numpydoc comes with the docs extra (make docs)").validate

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs" / "_ext"))
docs = importlib.import_module("specdesc_docs")

CHECKS = ("GL08", "PR01", "PR02", "RT01", "EX01")
#: a property is an attribute: it needs a docstring, not a signature's sections or an example
PROPERTY_CHECKS = ("GL08",)


def public_objects() -> list[tuple[str, tuple[str, ...]]]:
    """(dotted name, the checks that apply) for every public function, class, method and property."""
    out = []
    for mod, names in docs.api_layout().items():
        module = importlib.import_module(mod)
        for n in names:
            obj = getattr(module, n)
            if not (inspect.isclass(obj) or inspect.isfunction(obj)):
                continue
            out.append((f"{mod}.{n}", CHECKS))
            if not inspect.isclass(obj):
                continue
            for attr in dir(obj):
                if attr.startswith("_"):
                    continue
                value = inspect.getattr_static(obj, attr)
                owner = next((k for k in obj.__mro__ if attr in vars(k)), object)
                if not owner.__module__.startswith("specdesc"):
                    continue  # inherited from Python or a dependency (object, ABC, Exception...)
                if isinstance(value, property):
                    out.append((f"{mod}.{n}.{attr}", PROPERTY_CHECKS))
                elif inspect.isfunction(value) or isinstance(value, (classmethod, staticmethod)):
                    out.append((f"{mod}.{n}.{attr}", CHECKS))
    return out


OBJECTS = public_objects()


def test_the_public_names_are_found():
    names = {n for n, _ in OBJECTS}
    assert "specdesc.evaluation.retrieval_metrics" in names and "specdesc.Mesh.with_verts" in names
    assert len(names) > 200


@pytest.mark.parametrize("name,checks", OBJECTS, ids=[n for n, _ in OBJECTS])
def test_the_docstring_of(name, checks):
    errors = [f"{code} {msg}" for code, msg in validate(name)["errors"] if code in checks]
    assert not errors, f"{name}:\n  " + "\n  ".join(errors)
