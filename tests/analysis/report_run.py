"""One ``fopid-uam report`` run in-process, returning the ReportResult it wrote.

Used by the session fixture ``full_report`` (tests/conftest.py: the full report is
built once per pytest run and shared) and by the tests that need a run of their own.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from analysis import cli
from analysis.report import ReportResult, write_report


def run_report(out: Path, *extra: str) -> ReportResult:
    """``fopid-uam report --out out *extra`` through :func:`analysis.cli.main`."""
    results = []

    def capture(outdir, builders, **kw):
        res = write_report(outdir, builders, **kw)
        results.append(res)
        return res

    mp = pytest.MonkeyPatch()
    mp.setattr("analysis.report.write_report", capture)
    try:
        assert cli.main(["report", "--out", str(out), *extra]) == 0
    finally:
        mp.undo()
    return results[0]


def section(report: ReportResult, title_start: str):
    """The section of `report` whose title starts with `title_start` (exactly one)."""
    found = [s for s in report.sections if s.title.startswith(title_start)]
    assert len(found) == 1, [s.title for s in report.sections]
    return found[0]
