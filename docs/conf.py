"""Sphinx configuration of the specdesc documentation (``make docs``; warnings are errors)."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent / "_ext"))
os.environ.setdefault("MPLBACKEND", "Agg")

import specdesc  # noqa: E402

project = "specdesc"
author = "the specdesc developers"
copyright = "2026, the specdesc developers"
release = version = specdesc.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",  # the Markdown pages
    "sphinx_gallery.gen_gallery",
    "specdesc_docs",  # the config reference from the registries, the public-name and parameter checks
]

templates_path = ["_templates"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
myst_heading_anchors = 3

# Every measured figure the pages quote comes from one record, benchmarks/figures.json (its value, date and
# command): |name| in reStructuredText and {{ name }} in Markdown, so that no two pages can disagree.
FIGURES = {k: v for k, v in json.loads((ROOT / "benchmarks" / "figures.json").read_text()).items()
           if not k.startswith("_")}
rst_epilog = "\n".join(f".. |{k}| replace:: {v['value']}" for k, v in FIGURES.items())
myst_enable_extensions = ["substitution"]
myst_substitutions = {k: v["value"] for k, v in FIGURES.items()}
exclude_patterns = ["_build", "generated/gallery/*.ipynb", "**.md5", "**.py", "**.zip"]
html_theme = "pydata_sphinx_theme"
html_title = f"specdesc {version}"
html_theme_options = {"navigation_with_keys": False, "show_prev_next": False}
html_static_path: list[str] = []

autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"members": True, "inherited-members": False, "show-inheritance": True}
autodoc_typehints = "none"  # numpydoc sections say the types
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# numpydoc's validation of every documented name, as errors (-W): a docstring (GL08), every parameter
# documented (PR01) and none that the signature lacks (PR02), a Returns section (RT01). The Example
# (EX01) is checked by tests/test_docstrings.py, which tells a property (an attribute: a docstring is
# enough) from a method; numpydoc here cannot, and would ask every property for an example
numpydoc_validation_checks = {"GL08", "PR01", "PR02", "RT01"}
# registries are instances (numpydoc would read the Registry class's constructor as theirs), and numpydoc
# takes a first parameter named ``cls`` for a classmethod's implicit one (check_descriptor's is real)
# class attributes holding None or a type (Dataset.kind, perturbations.Strength) have no docstring of their own
numpydoc_validation_exclude = {r"\.__init__$", r"\._", r"\.[A-Z_]+$", r"\.check_descriptor$", r"\.kind$",
                               r"\.Strength$"}

sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples"),
    "gallery_dirs": "generated/gallery",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "matplotlib_animations": False,
    "image_scrapers": ("matplotlib",),
    "show_memory": False,
    "run_stale_examples": False,
}
nitpicky = False
suppress_warnings = ["autosummary.import_cycle"]
