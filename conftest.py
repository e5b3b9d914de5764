"""Shared by the tests and the doctests of fotf, uam and analysis.

* close the figures the examples draw (tests/conftest.py does the same for the
  tests; this one covers the doctests collected from the packages, which draw many
  figures in one process);
* load the simulator's numba kernels once per run, before the first test or
  doctest of a module that simulates (compile them on a fresh checkout, about a
  minute; then they load from numba's on-disk cache in a few seconds). Without it
  that cost is charged to whichever test happens to simulate first; the terminal
  summary reports it on its own line.
"""

import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parent
# the folders whose tests or doctests may run a simulation
_SIMULATING = {("uam",), ("analysis",), ("tests", "uam"), ("tests", "analysis"),
               ("tests", "fuzz"), ("docs",)}
_WARM_UP: dict[str, float] = {}


@pytest.fixture(autouse=True)
def _close_doctest_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="session")
def compiled_kernels() -> float:
    """Seconds spent loading (or compiling) the closed-loop kernels, once per run."""
    from uam import paper

    t0 = time.perf_counter()
    for variant in paper.VARIANTS:  # each variant's realisations, PID and FOPID
        paper.run(variant, t_final=0.05)
    _WARM_UP["seconds"] = time.perf_counter() - t0
    return _WARM_UP["seconds"]


@pytest.fixture(autouse=True)
def _kernels_loaded(request):
    """Request :func:`compiled_kernels` for the tests of the folders that simulate."""
    try:
        parts = Path(request.node.path).resolve().relative_to(ROOT).parts
    except ValueError:
        return
    if parts[:1] in _SIMULATING or parts[:2] in _SIMULATING:
        request.getfixturevalue("compiled_kernels")


def pytest_terminal_summary(terminalreporter):
    if "seconds" in _WARM_UP:
        terminalreporter.write_line(
            f"numba kernels of the simulator loaded (or compiled) once, before the first "
            f"test that simulates: {_WARM_UP['seconds']:.1f} s")
