"""The report written by ``fopid-uam report``: sections -> ``report.md`` and ``index.html``.

Each section is built by a function ``build(outdir: Path) -> Section`` that saves its
figures (PNG) into ``outdir`` and returns Markdown that refers to them by file name.
:func:`write_report` collects the sections, writes ``report.md`` next to the figures and a
self-contained ``index.html`` with every figure embedded as a data URI.
"""

from __future__ import annotations

import base64
import datetime as _dt
import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["Section", "write_report", "ReportResult"]


@dataclass
class Section:
    """One section of the report.

    Parameters
    ----------
    title : str
        Section heading (rendered as a level-2 heading).
    markdown : str
        Body in Markdown (tables, lists, images as ``![caption](file.png)``); headings
        inside it should start at level 3.
    figures : list of pathlib.Path
        PNG files the body refers to, already saved in the output folder.

    Examples
    --------
    >>> from analysis.report import Section
    >>> Section("Margins", "| a | b |\\n|---|---|\\n| 1 | 2 |").title
    'Margins'
    """

    title: str
    markdown: str
    figures: list[Path] = field(default_factory=list)


@dataclass
class ReportResult:
    """Paths written by :func:`write_report`.

    Attributes
    ----------
    markdown : pathlib.Path
        ``report.md``.
    html : pathlib.Path
        ``index.html`` (self-contained).
    sections : list of Section
        The sections, in order.

    Examples
    --------
    >>> import tempfile
    >>> from analysis.report import Section, write_report
    >>> with tempfile.TemporaryDirectory() as d:
    ...     res = write_report(d, [lambda out: Section("A", "text")])
    ...     (res.markdown.name, res.html.name, [s.title for s in res.sections])
    ('report.md', 'index.html', ['A'])
    """

    markdown: Path
    html: Path
    sections: list[Section]


_CSS = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto;
       padding: 0 1em; line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border: 1px solid #bbb; padding: 0.3em 0.7em; text-align: right; }
th { background: #eee; }
td:first-child, th:first-child { text-align: left; }
img { max-width: 100%; }
code { background: #f4f4f4; padding: 0 0.2em; }
pre { background: #f4f4f4; padding: 0.6em; overflow-x: auto; }
"""


def _embed_images(html: str, folder: Path) -> str:
    def repl(match: re.Match[str]) -> str:
        src = match.group(1)
        path = folder / src
        if src.startswith("data:") or not path.is_file():
            if not src.startswith("data:"):
                raise FileNotFoundError(f"report refers to a missing figure {src!r}")
            return match.group(0)
        data = base64.b64encode(path.read_bytes()).decode("ascii")
        return f'src="data:image/png;base64,{data}"'

    return re.sub(r'src="([^"]+)"', repl, html)


def _checked_outdir(outdir: Any) -> Path:
    from .output_paths import check_output_path

    try:
        return check_output_path(outdir, "folder")
    except (TypeError, ValueError) as err:
        raise type(err)(f"outdir: {err}") from err


def _checked_builders(builders: Any) -> list[Callable[[Path], Section]]:
    if isinstance(builders, str) or not isinstance(builders, Iterable):
        raise TypeError(f"builders must be a sequence of callables, got {builders!r}")
    builders = list(builders)
    for i, build in enumerate(builders):
        if not callable(build):
            raise TypeError(f"builders[{i}] must be callable (outdir -> Section), got {build!r}")
    return builders


def _checked_section(section: Any, i: int) -> Section:
    if not isinstance(section, Section):
        raise TypeError(f"builders[{i}] must return a Section, got {type(section).__name__}")
    return section


def write_report(
    outdir: str | Path,
    builders: Sequence[Callable[[Path], Section]],
    title: str = "fopid-uam report",
) -> ReportResult:
    """Build every section and write ``report.md`` and ``index.html`` into `outdir`.

    Parameters
    ----------
    outdir : str or pathlib.Path
        Output folder (created if missing).
    builders : sequence of callables
        Each takes the output folder and returns a :class:`Section`.
    title : str, optional
        Report title.

    Returns
    -------
    ReportResult
        Paths of the files written and the sections.

    Raises
    ------
    TypeError
        If `builders` is not a sequence of callables, a builder does not return a
        :class:`Section`, or `title` is not a string.
    ValueError
        If `outdir` cannot be a folder that is written (an empty name, an existing
        file, a place where nothing can be created); checked before any section
        is built (:func:`analysis.output_paths.check_output_path`).
    FileNotFoundError
        If a section refers to a figure that is not in `outdir`.

    Examples
    --------
    >>> import tempfile
    >>> from analysis.report import Section, write_report
    >>> with tempfile.TemporaryDirectory() as d:
    ...     res = write_report(d, [lambda out: Section("Hello", "Some *text*.")])
    ...     "<em>text</em>" in res.html.read_text()
    True
    """
    import markdown as md

    out = _checked_outdir(outdir)
    builders = _checked_builders(builders)
    if not isinstance(title, str):
        raise TypeError(f"title must be a string, got {title!r}")
    out.mkdir(parents=True, exist_ok=True)
    sections = [_checked_section(build(out), i) for i, build in enumerate(builders)]
    stamp = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    parts = [f"# {title}\n", f"Generated {stamp}.\n"]
    parts.append("## Contents\n")
    parts += [f"{i}. {s.title}" for i, s in enumerate(sections, 1)]
    parts.append("")
    for s in sections:
        parts.append(f"## {s.title}\n")
        parts.append(s.markdown.strip() + "\n")
    text = "\n".join(parts)
    md_path = out / "report.md"
    md_path.write_text(text, encoding="utf-8")
    body = md.markdown(text, extensions=["tables", "fenced_code"])
    html = (
        "<!DOCTYPE html>\n<html><head><meta charset='utf-8'>"
        f"<title>{title}</title><style>{_CSS}</style></head><body>\n"
        f"{_embed_images(body, out)}\n</body></html>\n"
    )
    html_path = out / "index.html"
    html_path.write_text(html, encoding="utf-8")
    return ReportResult(markdown=md_path, html=html_path, sections=sections)
