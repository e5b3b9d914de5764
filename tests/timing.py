"""pytest plugin behind ``make slow-list``: the CPU time of each test, and the slow list.

``python -m pytest -p tests.timing ...`` records the CPU time (``time.process_time``
of setup, call and teardown: what the test costs on a quiet machine, unlike its
wall-clock time on a busy one) of every test; with ``FOPID_SLOW_LIST=path`` it writes
the ids of the tests that took at least ``FOPID_SLOW_SECONDS`` (default 0.3) to that
file, in the format of tests/slow_tests.txt.
"""

from __future__ import annotations

import os
import time
from datetime import date
from pathlib import Path

import pytest

_CPU: dict[str, float] = {}


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    t0 = time.process_time()
    yield
    _CPU[item.nodeid] = time.process_time() - t0


def pytest_terminal_summary(terminalreporter):
    total = sum(_CPU.values())
    terminalreporter.write_line(f"CPU time of the {len(_CPU)} tests: {total:.1f} s")
    out = os.environ.get("FOPID_SLOW_LIST")
    if not out:
        return
    limit = float(os.environ.get("FOPID_SLOW_SECONDS", "0.3"))
    slow = sorted(k for k, v in _CPU.items() if v >= limit and k.startswith("tests/"))
    header = [
        "# Tests marked slow by tests/conftest.py (make quick leaves them out, make test runs",
        f"# them): those that took at least {limit:g} s of CPU time in a run of the tests not",
        f"# otherwise marked slow ({date.today()}, {os.cpu_count()} CPUs). Regenerate with",
        "# `make slow-list`. One node id a line.",
        "",
    ]
    Path(out).write_text("\n".join(header + slow) + "\n", encoding="utf-8")
    rest = sum(v for k, v in _CPU.items() if k not in set(slow))
    terminalreporter.write_line(f"{out}: {len(slow)} tests; the others took {rest:.1f} s")
