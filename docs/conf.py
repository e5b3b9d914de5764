"""Sphinx configuration for fopid-uam."""

from __future__ import annotations

import os
import runpy
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
os.environ.setdefault("MPLBACKEND", "Agg")

project = "fopid-uam"
author = "fopid-uam developers"
copyright = "2026, fopid-uam developers"  # noqa: A001

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.intersphinx",
    "sphinx.ext.viewcode",
    "numpydoc",
]

autosummary_generate = True
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
templates_path = ["_templates"]
exclude_patterns = ["_build", "scripts", "_static/generated/*.rst"]
html_theme = "pydata_sphinx_theme"
html_static_path = ["_static"]
html_theme_options = {"navigation_with_keys": False}
intersphinx_mapping: dict[str, tuple[str, None]] = {}
nitpicky = False


def _run_figure_scripts(app) -> None:  # noqa: ANN001
    """Run every ``docs/scripts/*.py``: they write figures and tables for the pages."""
    out = HERE / "_static" / "generated"
    out.mkdir(parents=True, exist_ok=True)
    for script in sorted((HERE / "scripts").glob("*.py")):
        runpy.run_path(str(script), run_name="__main__")


def setup(app):  # noqa: ANN001, ANN201
    app.connect("builder-inited", _run_figure_scripts)
