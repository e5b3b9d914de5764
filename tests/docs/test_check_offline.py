"""Tests of docs/check_offline.py, the offline check that make docs runs on the site."""

import importlib.util
from pathlib import Path

import pytest

_PATH = Path(__file__).resolve().parents[2] / "docs" / "check_offline.py"
_spec = importlib.util.spec_from_file_location("check_offline", _PATH)
check_offline = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(check_offline)


def _site(root: Path, page: str, mathjax: bool = True) -> Path:
    if mathjax:
        (root / "_static" / "mathjax").mkdir(parents=True)
        (root / "_static" / "mathjax" / "tex-chtml.js").write_text("// bundled")
    (root / "index.html").write_text(page)
    return root


LOCAL = ('<html><head><script src="_static/mathjax/tex-chtml.js"></script></head>'
         '<body><span class="math">\\(x\\)</span><a href="https://numpy.org/">np</a></body>'
         "</html>")


@pytest.mark.parametrize("suffix", ["", "?v=20daa33d"])
def test_local_site_passes_and_counts_formula_pages(tmp_path, capsys, suffix):
    page = LOCAL.replace("tex-chtml.js", "tex-chtml.js" + suffix)
    assert check_offline.main([str(_site(tmp_path, page))]) == 0
    assert "1 pages, 1 with formulas, no remote assets" in capsys.readouterr().out


@pytest.mark.parametrize(
    "tag",
    [
        '<script src="https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-chtml.js"></script>',
        '<link rel="stylesheet" href="//cdn.example.org/x.css">',
    ],
)
def test_remote_assets_fail(tmp_path, capsys, tag):
    page = LOCAL.replace("</head>", tag + "</head>")
    assert check_offline.main([str(_site(tmp_path, page))]) == 1
    assert "from another host" in capsys.readouterr().err


def test_formulas_without_bundled_mathjax_fail(tmp_path, capsys):
    page = LOCAL.replace('<script src="_static/mathjax/tex-chtml.js"></script>', "")
    assert check_offline.main([str(_site(tmp_path, page, mathjax=False))]) == 1
    err = capsys.readouterr().err
    assert "MathJax is not bundled" in err and "does not load the bundled MathJax" in err
