"""Peer cases from python-control control/tests/sysnorm_test.py (continuous SISO)."""

import warnings

import numpy as np
import pytest

import fotf


def test_norm_1st_order_stable_system():
    # sysnorm_test.py::test_norm_1st_order_stable_system (MATLAB values, np.allclose)
    G1 = fotf.fotf("1/(s+1)")
    assert np.allclose(fotf.norm(G1, p="inf", tol=1e-9), 1.0)
    assert np.allclose(fotf.norm(G1, p=2), 0.707106781186547)


def test_norm_1st_order_unstable_system():
    # sysnorm_test.py::test_norm_1st_order_unstable_system: L-inf finite, H2 inf
    G2 = fotf.fotf("1/(1-s)")
    assert np.allclose(fotf.norm(G2, p="inf", tol=1e-9), 1.0)
    with pytest.warns(UserWarning, match="System is unstable!"):
        assert fotf.norm(G2, p=2) == float("inf")


def test_norm_2nd_order_system_imag_poles():
    # sysnorm_test.py::test_norm_2nd_order_system_imag_poles
    G3 = fotf.fotf("1/(s^2+1)")
    with pytest.warns(UserWarning, match="imaginary axis"):
        assert fotf.norm(G3, p="inf") == float("inf")
    with pytest.warns(UserWarning):
        assert fotf.norm(G3, p=2) == float("inf")


def test_norm_docstring_example():
    # control.norm's docstring: tf([1], [1, 2, 1]) -> 0.5 (H2), 1.0 (L-inf), 3 decimals
    G = fotf.fotf("1/(s^2+2*s+1)")
    assert round(fotf.norm(G, 2), 3) == 0.5
    assert round(fotf.norm(G, "inf", tol=1e-5, method="scipy"), 3) == 1.0


def test_norm_fractional_and_conventions():
    # beyond python-control: a branch point s^-0.3 at the origin has a finite H2 norm
    # (|G|^2 ~ omega^-0.6 is integrable), a pole of order >= 1/2 an infinite one
    G = fotf.fotf("1/(s^0.3*(s+1))")
    assert fotf.norm(G, 2) == pytest.approx(fotf.h2_norm(G), rel=1e-14)
    assert np.isfinite(fotf.norm(G, 2))
    with pytest.warns(UserWarning, match="imaginary axis"):
        assert fotf.norm(fotf.fotf("1/(s^0.5*(s+1))"), 2) == float("inf")
    with pytest.warns(UserWarning, match="direct feedthrough"):
        assert fotf.norm(fotf.fotf("(s+2)/(s+1)"), 2) == float("inf")
    with pytest.warns(UserWarning, match="relative order 0.4"):
        assert fotf.norm(fotf.fotf("1/(s^0.4+1)"), 2) == float("inf")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert fotf.norm(fotf.fotf("1/(1-s)"), 2, print_warning=False) == float("inf")
    for bad in ({"p": 1}, {"p": True}, {"tol": 0.0}, {"method": "lapack"}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            fotf.norm(G, **bad)
