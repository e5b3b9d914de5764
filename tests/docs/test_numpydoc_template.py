"""docs/conf.py compiles numpydoc's docstring template once per build.

What must hold: the docstrings numpydoc renders through the wrapper are the ones it
renders on its own (its template compiled anew for each), and the template is
compiled once for a builder, not once per docstring.
"""

import runpy
from pathlib import Path

import numpydoc.docscrape_sphinx as sphinx_scrape
import numpydoc.numpydoc as npd
import pytest

import fotf

_CONF = Path(__file__).resolve().parents[2] / "docs" / "conf.py"


@pytest.fixture
def wrapped(monkeypatch):
    monkeypatch.setattr(npd, "get_doc_object", sphinx_scrape.get_doc_object)
    runpy.run_path(str(_CONF))["_reuse_numpydoc_template"]()
    assert npd.get_doc_object is not sphinx_scrape.get_doc_object
    return npd.get_doc_object


def test_rendered_docstrings_are_numpydocs_own(wrapped, monkeypatch):
    compiles = []
    real = sphinx_scrape.SandboxedEnvironment.get_template

    def counting(self, name, *args, **kwargs):
        compiles.append(name)
        return real(self, name, *args, **kwargs)

    monkeypatch.setattr(sphinx_scrape.SandboxedEnvironment, "get_template", counting)
    objects = [fotf.FOTF, fotf.FOTF.poles, fotf.fotf, fotf.stability, fotf.FOPID]
    for obj in objects:
        own = str(sphinx_scrape.get_doc_object(obj, config={}))
        assert str(wrapped(obj, config={})) == own
    # numpydoc's own calls compiled once each; the wrapper once in all
    assert len(compiles) == len(objects) + 1
