"""The examples in the docstrings run and print what they say (issue 34: an Example that runs)."""

import doctest
import importlib
import importlib.util
import pkgutil

import pytest

import specdesc

MODULES = sorted(m.name for m in pkgutil.walk_packages(specdesc.__path__, "specdesc.")
                 if m.name != "specdesc.__main__")


@pytest.mark.parametrize("name", [m for m in MODULES
                                  if ">>>" in (importlib.util.find_spec(m).loader.get_source(m) or "")])
def test_the_docstring_examples_of(name):
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    result = doctest.testmod(importlib.import_module(name), optionflags=flags)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples of {name} failed"
