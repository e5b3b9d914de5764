"""Doctests of fotf, uam and analysis: close the figures their examples draw.

(tests/conftest.py does the same for the tests; this one covers the doctests
collected from the packages, which draw many figures in one process.)
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402


@pytest.fixture(autouse=True)
def _close_doctest_figures():
    yield
    plt.close("all")
