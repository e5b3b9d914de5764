"""Sphinx configuration for fopid-uam."""

from __future__ import annotations

import hashlib
import os
import runpy
import shutil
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
_GALLERY = HERE / "auto_examples"


def _sources_digest() -> bytes:
    """Hash of what every script reads: the packages' modules and the benchmark run."""
    root = HERE.parent
    digest = hashlib.sha256()
    files = [p for pkg in ("fotf", "uam", "analysis") for p in sorted((root / pkg).rglob("*.py"))]
    for path in [*files, root / "benchmarks" / "results.json"]:
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.digest()


# Across clones, the outputs of the scripts and of the gallery's examples are also kept
# in a cache outside the clone (FOPID_DOCS_CACHE, by default
# $XDG_CACHE_HOME/fopid-uam/docs or ~/.cache/fopid-uam/docs; FOPID_DOCS_CACHE=off
# turns it off), each under a hash of everything it is computed from: the script or
# example, the packages' sources, benchmarks/ (results.json and the code the
# performance table imports), this file, and the versions of Python and of every
# installed distribution. A new clone of sources already built on this machine copies
# them instead of recomputing them (minutes); a change to any of these inputs misses.
# Only outputs computed in a build are stored, never ones restored or left over.
def _cache_root() -> Path | None:
    value = os.environ.get("FOPID_DOCS_CACHE", "")
    if value == "off":
        return None
    if value:
        return Path(value)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "fopid-uam" / "docs"


def _inputs_digest() -> bytes:
    """Hash of the inputs every cached output shares (see above)."""
    from importlib import metadata

    root = HERE.parent
    digest = hashlib.sha256(_sources_digest())
    for path in [*sorted((root / "benchmarks").glob("*.py")), Path(__file__)]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    dists = sorted({f"{d.metadata['Name']}=={d.version}" for d in metadata.distributions()})
    digest.update("\n".join([sys.version, *dists]).encode())
    return digest.digest()


def _cache_entry(kind: str, source: Path, common: bytes) -> Path | None:
    root = _cache_root()
    if root is None:
        return None
    key = hashlib.sha256(common + source.read_bytes()).hexdigest()[:32]
    return root / kind / f"{source.stem}-{key}"


def _restore(entry: Path | None, dest: Path) -> bool:
    """Copy a cache entry's files into `dest`; False when there is none."""
    if entry is None or not (entry / "MANIFEST").is_file():
        return False
    for rel in (entry / "MANIFEST").read_text(encoding="utf-8").splitlines():
        target = dest / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(entry / "files" / rel, target)
    return True


def _store(entry: Path | None, src: Path, rels: list[str]) -> None:
    """Keep the files `rels` of `src` as the cache entry (written aside, then renamed)."""
    if entry is None or entry.exists() or not rels:
        return
    tmp = entry.with_name(f"{entry.name}.tmp{os.getpid()}")
    try:
        for rel in rels:
            (tmp / "files" / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src / rel, tmp / "files" / rel)
        (tmp / "MANIFEST").write_text("\n".join(rels), encoding="utf-8")
        tmp.rename(entry)
    except OSError:  # another build stored it first, or the cache is not writable
        shutil.rmtree(tmp, ignore_errors=True)


def _files(folder: Path) -> dict[str, int]:
    return {str(p.relative_to(folder)): p.stat().st_mtime_ns
            for p in folder.rglob("*") if p.is_file() and not p.name.startswith(".")}


def _run_figure_scripts(app) -> None:  # noqa: ANN001
    """Run the ``docs/scripts/*.py`` whose inputs changed since their last run."""
    _GENERATED.mkdir(parents=True, exist_ok=True)
    common = _sources_digest()
    shared = _inputs_digest()
    for script in sorted((HERE / "scripts").glob("*.py")):
        key = hashlib.sha256(common + script.read_bytes()).hexdigest()
        stamp = _GENERATED / f".{script.stem}.sha256"
        rerun = os.environ.get("FOPID_DOCS_RERUN") == "1"
        if not rerun and stamp.is_file() and stamp.read_text() == key:
            continue
        entry = _cache_entry("scripts", script, shared)
        if rerun or not _restore(entry, _GENERATED):
            before = _files(_GENERATED)
            runpy.run_path(str(script), run_name="__main__")
            after = _files(_GENERATED)
            _store(entry, _GENERATED, sorted(k for k, v in after.items() if before.get(k) != v))
        stamp.write_text(key)


def _gallery_outputs(stem: str) -> list[str]:
    """The files sphinx-gallery writes for the example `stem`, relative to its folder."""
    images = [p for p in (_GALLERY / "images").glob(f"sphx_glr_{stem}_*.png")
              if p.stem[len(stem) + 10:].isdigit()]
    thumb = _GALLERY / "images" / "thumb" / f"sphx_glr_{stem}_thumb.png"
    files = [*_GALLERY.glob(f"{stem}.*"), *images, *([thumb] if thumb.is_file() else [])]
    return sorted(str(p.relative_to(_GALLERY)) for p in files)


_GALLERY_RUN: dict[str, tuple[Path | None, str | None]] = {}


def _md5(path: Path) -> str | None:
    return path.read_text(encoding="utf-8").strip() if path.is_file() else None


def _restore_gallery(app) -> None:  # noqa: ANN001
    """Before sphinx-gallery: an example never built in this clone comes from the cache."""
    shared = _inputs_digest()
    for example in sorted((HERE / "examples").glob("plot_*.py")):
        md5 = _GALLERY / f"{example.name}.md5"
        entry = _cache_entry("gallery", example, shared)
        if md5.is_file() or not _restore(entry, _GALLERY):
            _GALLERY_RUN[example.stem] = (entry, _md5(md5))


def _store_gallery(app, exception) -> None:  # noqa: ANN001
    """After a successful build: keep the examples sphinx-gallery executed in it."""
    if exception is not None:
        return
    for stem, (entry, md5_before) in _GALLERY_RUN.items():
        source = HERE / "examples" / f"{stem}.py"
        now = _md5(_GALLERY / f"{stem}.py.md5")
        if now is not None and now != md5_before and now == hashlib.md5(
                source.read_bytes()).hexdigest():
            _store(entry, _GALLERY, _gallery_outputs(stem))


def _reuse_numpydoc_template() -> None:
    """Compile numpydoc's docstring template once per build, not once per docstring.

    numpydoc 1.x's ``docscrape_sphinx.get_doc_object`` builds a new Jinja environment
    and compiles ``numpydoc_docstring.rst`` on every call (2500 times here, about a
    tenth of the build). The wrapper keeps the template it compiled for a builder and
    passes it on, which numpydoc then uses as it is (``config["template"]``).
    """
    import numpydoc.docscrape as scrape
    import numpydoc.docscrape_sphinx as sphinx_scrape
    import numpydoc.numpydoc as npd

    original = sphinx_scrape.get_doc_object
    if getattr(npd.get_doc_object, "_reuses_template", False):
        return
    compiled: dict[int, object] = {}

    def get_doc_object(obj, what=None, doc=None, config=None, builder=None):  # noqa: ANN001, ANN202
        config = {} if config is None else config
        template = compiled.get(id(builder))
        if template is None:
            result = original(obj, what=what, doc=doc, config=config, builder=builder)
            # a numpydoc that no longer passes its template this way: left as it is
            compiled[id(builder)] = config.get("template", False)
            return result
        if template is False:
            return original(obj, what=what, doc=doc, config=config, builder=builder)
        config["template"] = template
        return scrape.get_doc_object(obj, what=what, doc=doc, config=config,
                                     class_doc=sphinx_scrape.SphinxClassDoc,
                                     func_doc=sphinx_scrape.SphinxFunctionDoc,
                                     obj_doc=sphinx_scrape.SphinxObjDoc)

    get_doc_object._reuses_template = True
    npd.get_doc_object = get_doc_object


def setup(app):  # noqa: ANN001, ANN201
    _reuse_numpydoc_template()
    app.connect("builder-inited", _restore_gallery, priority=100)  # before sphinx-gallery
    app.connect("builder-inited", _run_figure_scripts)
    app.connect("build-finished", _store_gallery)
