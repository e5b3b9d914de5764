"""Tests of the report writer."""

import base64
import re

import matplotlib.pyplot as plt
import pytest

from analysis.report import Section, write_report


def _figure_section(out):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [1, 0])
    path = out / "line.png"
    fig.savefig(path)
    body = "A table:\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n![a line](line.png)"
    return Section("Figure", body, [path])


def test_html_is_self_contained(tmp_path):
    res = write_report(tmp_path, [_figure_section])
    html = res.html.read_text()
    # the figure is embedded, byte for byte, and no file reference is left
    match = re.search(r'src="data:image/png;base64,([^"]+)"', html)
    assert match is not None
    assert base64.b64decode(match.group(1)) == (tmp_path / "line.png").read_bytes()
    assert 'src="line.png"' not in html
    assert "<table>" in html and "<td>2</td>" in html


def test_markdown_lists_sections_in_order(tmp_path):
    builders = [lambda out: Section("First", "one"), lambda out: Section("Second", "two")]
    text = write_report(tmp_path, builders).markdown.read_text()
    assert text.index("## First") < text.index("## Second")
    assert "1. [First](#first)" in text and "2. [Second](#second)" in text


def test_missing_figure_is_an_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.png"):
        write_report(tmp_path, [lambda out: Section("Broken", "![x](missing.png)")])
