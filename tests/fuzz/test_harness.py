"""The fuzz harness itself: each rule of :func:`assert_clean` catches what it should."""

import time
import warnings

import numpy as np
import pytest

from tests.fuzz.harness import Outcome, assert_clean, check_finite


def _refuse(order):
    raise ValueError(f"order must be <= 10, got {order}")


def test_clean_return_and_clean_refusal():
    out = assert_clean(np.sqrt, 4.0)
    assert isinstance(out, Outcome) and out.value == 2.0 and not out.raised
    out = assert_clean(_refuse, 11, names=("order",))
    assert out.raised and "order" in str(out.error)


def test_refusal_must_name_an_argument():
    with pytest.raises(AssertionError, match="names none of"):
        assert_clean(_refuse, 11, names=("omega",))


def test_other_exception_types_fail():
    with pytest.raises(AssertionError, match="OverflowError"):
        assert_clean(lambda: 10.0**400)


def test_nan_and_inf_results_fail_unless_inf_allowed():
    with pytest.raises(AssertionError, match="NaN"):
        assert_clean(lambda: {"gm": np.array([1.0, np.nan])})
    with pytest.raises(AssertionError, match="infinite"):
        assert_clean(lambda: (1.0, float("inf")))
    assert assert_clean(lambda: float("inf"), allow_inf=True).value == float("inf")


def test_warned_overflow_fails():
    def warn():
        warnings.warn("overflow encountered", RuntimeWarning, stacklevel=1)
        return 0.0

    with pytest.raises(AssertionError, match="RuntimeWarning"):
        assert_clean(warn)


def test_time_limit_interrupts():
    start = time.perf_counter()
    with pytest.raises(AssertionError, match="longer than"):
        assert_clean(time.sleep, 5.0, seconds=0.2)
    assert time.perf_counter() - start < 2.0


def test_check_finite_walks_objects():
    class Holder:
        def __init__(self):
            self.coef = np.array([1.0, np.nan])

    assert "NaN" in check_finite([Holder()])
    assert check_finite({"a": (1, 2.0, 3j)}) is None
