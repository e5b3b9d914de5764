"""Sphinx configuration for fopid-uam."""

from __future__ import annotations

import hashlib
import os
import runpy
import sys
import zlib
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
    "sphinx_gallery.gen_gallery",
    "sphinx-mathjax-offline",  # MathJax bundled into _static/mathjax: formulas render offline
]

autosummary_generate = True
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
templates_path = ["_templates"]
exclude_patterns = [
    "_build",
    "scripts",
    "_static/generated/*.rst",
    "examples/*.rst",
    "auto_examples/*.ipynb",
    "auto_examples/*.py",
    "auto_examples/*.zip",
    "auto_examples/*.json",
    "auto_examples/*.md5",
]
html_theme = "pydata_sphinx_theme"
html_static_path = ["_static"]
html_theme_options = {"navigation_with_keys": False}
nitpicky = False

# intersphinx: links into the projects we build on. The build must not need the
# network (CI reaches package registries only), so by default each inventory is a
# small hand-kept excerpt (docs/_intersphinx/<name>.txt: name, role, page) turned
# into an objects.inv here; FOPID_DOCS_INTERSPHINX=online uses the full remote ones.
_INTERSPHINX = {
    "numpy": "https://numpy.org/doc/stable/",
    "scipy": "https://docs.scipy.org/doc/scipy/",
    "matplotlib": "https://matplotlib.org/stable/",
    "sympy": "https://docs.sympy.org/latest/",
    "control": "https://python-control.readthedocs.io/en/0.10.2/",
}


def _local_inventory(name: str) -> str:
    """Write ``_build/_intersphinx/<name>.inv`` from ``_intersphinx/<name>.txt``."""
    lines = []
    for line in (HERE / "_intersphinx" / f"{name}.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            obj, role, uri = line.split()
            lines.append(f"{obj} {role} 1 {uri} -\n")
    header = (f"# Sphinx inventory version 2\n# Project: {name}\n# Version: \n"
              "# The remainder of this file is compressed using zlib.\n")
    out = HERE / "_build" / "_intersphinx" / f"{name}.inv"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(header.encode() + zlib.compress("".join(lines).encode()))
    return str(out)


if os.environ.get("FOPID_DOCS_INTERSPHINX") == "online":
    intersphinx_mapping = {k: (url, None) for k, url in _INTERSPHINX.items()}
else:
    intersphinx_mapping = {k: (url, _local_inventory(k)) for k, url in _INTERSPHINX.items()}
intersphinx_timeout = 5

# the examples gallery: every docs/examples/plot_*.py runs during the build and its
# first figure is the thumbnail
sphinx_gallery_conf = {
    "examples_dirs": str(HERE / "examples"),
    "gallery_dirs": str(HERE / "auto_examples"),
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",  # plot_0N_*: ours first, in order
    "download_all_examples": False,
    "abort_on_example_error": True,
    "reset_modules": ("matplotlib",),
    "remove_config_comments": True,
    "show_memory": False,
    "min_reported_time": 1000,
    "backreferences_dir": None,
    "doc_module": (),
    "image_scrapers": ("matplotlib",),
    # its timing pages load jQuery/DataTables from a CDN: not offline
    "write_computation_times": False,
}


# docs/scripts/*.py write the pages' figures and tables into _static/generated. A
# script reruns only when its inputs changed: its own text, the packages' sources or
# benchmarks/results.json (a hash of them is kept next to its outputs), so that a
# build with nothing changed does not recompute minutes of figures, and Sphinx does
# not see new files and re-read the pages that include them. FOPID_DOCS_RERUN=1
# reruns every script; deleting docs/_static/generated does too.
_GENERATED = HERE / "_static" / "generated"


def _sources_digest() -> bytes:
    """Hash of what every script reads: the packages' modules and the benchmark run."""
    root = HERE.parent
    digest = hashlib.sha256()
    files = [p for pkg in ("fotf", "uam", "analysis") for p in sorted((root / pkg).rglob("*.py"))]
    for path in [*files, root / "benchmarks" / "results.json"]:
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.digest()


def _run_figure_scripts(app) -> None:  # noqa: ANN001
    """Run the ``docs/scripts/*.py`` whose inputs changed since their last run."""
    _GENERATED.mkdir(parents=True, exist_ok=True)
    common = _sources_digest()
    for script in sorted((HERE / "scripts").glob("*.py")):
        key = hashlib.sha256(common + script.read_bytes()).hexdigest()
        stamp = _GENERATED / f".{script.stem}.sha256"
        if (os.environ.get("FOPID_DOCS_RERUN") != "1" and stamp.is_file()
                and stamp.read_text() == key):
            continue
        runpy.run_path(str(script), run_name="__main__")
        stamp.write_text(key)


def setup(app):  # noqa: ANN001, ANN201
    app.connect("builder-inited", _run_figure_scripts)
