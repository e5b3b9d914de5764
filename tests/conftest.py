"""Shared fixtures: close figures, and check that no test leaves defaults changed."""

import copy
import os

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from hypothesis import settings  # noqa: E402

import fotf.config  # noqa: E402

# CI runs a fixed, reproducible set of examples; local runs explore new ones.
settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("dev", print_blob=True)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


@pytest.fixture(autouse=True)
def _defaults_unchanged():
    before = copy.deepcopy(fotf.config.defaults)
    yield
    # modules may register new defaults when first imported; existing ones must stay
    after = {key: fotf.config.defaults.get(key) for key in before}
    assert after == before, "a test changed fotf.config.defaults"


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")
