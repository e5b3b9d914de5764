"""Test runs are reproducible: the Hypothesis profile loaded by tests/conftest.py."""

from __future__ import annotations

import os

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytestmark = pytest.mark.skipif(
    os.environ.get("HYPOTHESIS_PROFILE", "ci") != "ci",
    reason="a profile other than the reproducible default was chosen on purpose",
)


def _drawn(profile: settings | None = None) -> list:
    seen = []

    def collect(x, text):
        seen.append((x, text))

    run = given(st.floats(allow_nan=False), st.text(max_size=5))(collect)
    (run if profile is None else settings(profile)(run))()
    return seen


def test_default_profile_is_derandomised_without_database():
    current = settings()
    assert current.derandomize is True
    assert current.database is None  # no example replayed from .hypothesis/
    assert current.deadline is None  # no timing-dependent failures


def test_the_same_examples_every_run():
    first, second = _drawn(), _drawn()
    assert len(first) > 10 and first == second


def test_random_profile_explores():
    random = settings.get_profile("random")
    assert random.derandomize is False and random.database is None
    first, second = _drawn(random), _drawn(random)
    assert first != second
