"""The documentation's generators and checks (docs/_ext/specdesc_docs.py); `make docs` builds the site."""

import importlib
import sys
from pathlib import Path

import pytest

pytest.importorskip("sphinx", reason="the docs extra is not installed (make docs installs it)")
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs" / "_ext"))
docs = importlib.import_module("specdesc_docs")


def _doc(f):
    import inspect

    return inspect.cleandoc(f.__doc__).splitlines()


def test_a_parameters_section_that_leaves_out_or_invents_a_parameter_is_named():
    def good(a, b=1, *, c=None, **kw):
        """Do it.

        Parameters
        ----------
        a, b : int
        c : str, optional
            What c is.
        **kw
            Passed on.

        Returns
        -------
        int
        """

    def bad(a, d=2):
        """Do it.

        Parameters
        ----------
        a : int
        e : float
        """

    def none(a):
        """No section at all."""

    assert docs.documented_parameters(_doc(good)) == ["a", "b", "c", "**kw"]
    assert docs.parameter_mismatch(good, _doc(good)) is None
    assert docs.parameter_mismatch(bad, _doc(bad)) == ("its Parameters section does not match its signature; "
                                                       "not documented: d; not in the signature: e")
    assert docs.parameter_mismatch(none, _doc(none)) is None


def test_every_public_name_is_placed_on_exactly_one_api_page():
    layout = docs.api_layout()
    placed = [f"{m}.{n}" for m, names in layout.items() for n in names]
    assert len(placed) == len(set(placed))
    for m in docs.PUBLIC:
        mod = importlib.import_module(m)
        for n in docs.public_names(m):  # on its own module's page, or on an earlier one that exports it
            obj = getattr(mod, n)
            homes = [k for k, names in layout.items() for x in names
                     if getattr(importlib.import_module(k), x) is obj and (x == n or not isinstance(obj, (int, str)))]
            assert homes, f"{m}.{n} has no page"


def test_every_figure_the_pages_quote_has_one_measured_record():
    """Issue 32: the pages disagreed (the benchmark 58.5 min on one, 77 on another): every figure is a
    substitution from benchmarks/figures.json, with its value, date and command, and every substitution a
    page uses is there."""
    import json
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    figures = {k: v for k, v in json.loads((root / "benchmarks" / "figures.json").read_text()).items()
               if not k.startswith("_")}
    for name, fig in figures.items():
        assert set(fig) >= {"value", "date", "command"}, name
        assert fig["value"] and "TBD" not in fig["value"], name
        assert re.fullmatch(r"\d{4}-\d{2}-\d{2}", fig["date"]), name
    used = set()
    for page in (root / "docs").glob("*.rst"):
        used |= set(re.findall(r"\|(\w+)\|", page.read_text()))
    for page in (root / "docs").glob("*.md"):
        used |= set(re.findall(r"\{\{\s*(\w+)\s*\}\}", page.read_text()))
    assert used <= set(figures), sorted(used - set(figures))
    assert {"bench_run", "paper_run", "tuning_run", "sweep_values"} <= used
